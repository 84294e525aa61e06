// output.xyz_every: the shear's extended XYZ trajectory (for OVITO) parsed back: frame count, header keys,
// the sheared cell as Lattice with its tilt the Lees-Edwards offset, positions as in run.h5.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "RunCli.hpp"
#include "unit/io/H5Reader.hpp"

using namespace edwards::test;

namespace {

struct Frame {
    std::string header;
    std::vector<double> lattice;        ///< ax ay az bx by bz cx cy cz [m]
    std::vector<std::vector<double>> rows;  ///< per particle: the numbers after the species
};

/// The value of key="..." or key=word in an extended XYZ comment line.
std::string key_value(const std::string& header, const std::string& key) {
    const std::size_t at = header.find(" " + key + "=") != std::string::npos ? header.find(" " + key + "=") + 1
                                                                              : header.find(key + "=");
    REQUIRE(at != std::string::npos);
    std::size_t begin = at + key.size() + 1, end;
    if (header[begin] == '"') {
        end = header.find('"', begin + 1);
        ++begin;
    } else {
        end = header.find(' ', begin);
    }
    return header.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

std::vector<Frame> parse(const fs::path& path) {
    std::ifstream in(path);
    std::vector<Frame> frames;
    std::string line;
    while (std::getline(in, line)) {
        const long n = std::stol(line);
        Frame f;
        REQUIRE(std::getline(in, f.header));
        std::istringstream lat(key_value(f.header, "Lattice"));
        for (double v; lat >> v;) f.lattice.push_back(v);
        for (long i = 0; i < n; ++i) {
            REQUIRE(std::getline(in, line));
            std::istringstream row(line);
            std::string species;
            row >> species;
            std::vector<double> v;
            for (double x; row >> x;) v.push_back(x);
            f.rows.push_back(v);
        }
        frames.push_back(std::move(f));
    }
    return frames;
}

}  // namespace

TEST_CASE("edwards run: output.xyz_every writes a multi-frame extended XYZ trajectory whose Lattice is the sheared cell") {
    TempDir work("xyz_trajectory");
    const std::string scene = std::string(EDWARDS_SOURCE_DIR) + "/protocols/shear_200.toml";
    const CliResult r = run_cli({"run", scene, "--out", (work / "s").string(), "--quiet", "--set", "shear.n=64",
                                 "--set", "shear.replicas=1", "--set", "shear.preshear_strain=0.2", "--set",
                                 "shear.equilibration_strain=0.2", "--set", "shear.measure_strain=2", "--set",
                                 "shear.samples=100", "--set", "output.trajectory_every=10", "--set",
                                 "output.xyz_every=10"},
                                work);
    INFO(r.err);
    REQUIRE(r.status == 0);
    const fs::path xyz = work / "s" / "trajectories" / "shear_frictionless_I0.01.xyz";
    REQUIRE(fs::exists(xyz));
    const std::vector<Frame> frames = parse(xyz);
    REQUIRE(frames.size() == 10);  // samples 0, 10, ..., 90

    // The same frames in run.h5 (H5MD, nm): positions (F, N, 3), box edges (F, 3, 3) as rows.
    const H5Reader h5(work / "s" / "run.h5");
    const std::string g = "particles/frictionless_I0.01/";
    const std::vector<double> x_nm = h5.doubles(g + "position/value");
    const std::vector<double> edges_nm = h5.doubles(g + "box/edges/value");
    const std::vector<std::int64_t> steps = h5.int64s(g + "position/step");
    REQUIRE(x_nm.size() == 10 * 64 * 3);
    int wraps = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        INFO("frame " << f);
        const Frame& fr = frames[f];
        CHECK(key_value(fr.header, "Properties") == "species:S:1:pos:R:3:radius:R:1:velo:R:3:type:I:1");
        CHECK(key_value(fr.header, "Origin") == "0 0 0");
        CHECK(key_value(fr.header, "pbc") == "T T T");
        CHECK(std::stoll(key_value(fr.header, "Step")) == steps[f]);
        REQUIRE(fr.lattice.size() == 9);
        REQUIRE(fr.rows.size() == 64);
        // a = (Lx, 0, 0), b = (offset, Ly, 0), c = (0, 0, Lz), the offset in [0, Lx); 1e-12: metres
        // and nanometres are two conversions of one reduced number.
        const double Lx = fr.lattice[0], tilt = fr.lattice[3];
        CHECK(fr.lattice[1] == 0);
        CHECK(fr.lattice[5] == 0);
        CHECK(fr.lattice[6] == 0);
        CHECK(fr.lattice[7] == 0);
        CHECK(tilt >= 0);
        CHECK(tilt < Lx);
        for (int k = 0; k < 9; ++k) CHECK(fr.lattice[k] == Approx(edges_nm[9 * f + k] * 1e-9).margin(1e-12 * Lx));
        if (f > 0 && tilt < frames[f - 1].lattice[3]) ++wraps;
        for (std::size_t i = 0; i < 64; ++i)
            for (int d = 0; d < 3; ++d)
                CHECK(fr.rows[i][d] == Approx(x_nm[(f * 64 + i) * 3 + d] * 1e-9).margin(1e-12 * Lx));
    }
    CHECK(wraps >= 1);  // a strain of 1.8 over the frames (Lx / Ly ~ 1): the offset wrapped past Lx
}
