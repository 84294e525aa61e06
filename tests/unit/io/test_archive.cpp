// Checkpoint archives: round trip, and refusal of truncated, foreign, bit-flipped or inconsistent files.
#include <catch2/catch.hpp>

#include <array>
#include <cstring>
#include <iterator>
#include <stdexcept>
#include <fstream>
#include <string>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/io/Archive.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;

TEST_CASE("Archive: truncated, foreign or mismatched checkpoints are refused with the file named") {
    test::ScratchDir dir("archive");
    ArchiveWriter w("kind-a");
    w.put(1.5);
    w.put(std::vector<Vec3>{Vec3(1, 2, 3)});
    w.save(dir.path / "a.ckpt");
    {
        ArchiveReader r(dir.path / "a.ckpt", "kind-a");
        CHECK(r.get_double() == 1.5);
        CHECK(r.get_vector<Vec3>().at(0) == Vec3(1, 2, 3));
        CHECK(r.at_end());
    }
    CHECK_THROWS_WITH(ArchiveReader(dir.path / "a.ckpt", "kind-b"), Catch::Contains("expected 'kind-b'"));
    {
        ArchiveReader r(dir.path / "a.ckpt", "kind-a");
        CHECK_THROWS_WITH(r.get_int(), Catch::Contains("a.ckpt") && Catch::Contains("expected 'i'"));
    }
    const std::string bytes = w.sealed();
    for (long cut : {1L, 5L, 13L, 30L}) {  // inside the trailer, the trailer exactly, into the records
        INFO("cut " << cut);
        std::ofstream(dir.path / "t.ckpt", std::ios::binary).write(bytes.data(), long(bytes.size()) - cut);
        CHECK_THROWS_WITH(ArchiveReader(dir.path / "t.ckpt", "kind-a"),
                          Catch::Contains("t.ckpt") && Catch::Contains("truncated"));
    }
    std::ofstream(dir.path / "junk.ckpt") << "hello";
    CHECK_THROWS_WITH(ArchiveReader(dir.path / "junk.ckpt", "kind-a"), Catch::Contains("bad magic"));
    std::string v1 = bytes;
    v1[7] = '1';  // the format before checksums
    std::ofstream(dir.path / "v1.ckpt", std::ios::binary).write(v1.data(), long(v1.size()));
    CHECK_THROWS_WITH(ArchiveReader(dir.path / "v1.ckpt", "kind-a"), Catch::Contains("older build"));
}

TEST_CASE("Archive: CRC-32 is zlib's (check value of '123456789')") {
    const std::string s = "123456789";
    CHECK(archive_crc32(s.data(), s.size()) == 0xCBF43926u);  // the standard CRC-32 check value
    CHECK(archive_crc32(s.data(), 0) == 0u);
}

TEST_CASE("Archive: every single-bit flip, in every record kind and in the trailer, is refused") {
    test::ScratchDir dir("archive_flip");
    ArchiveWriter w("kind-a");  // one record of every kind
    w.put(1.5);
    w.put(std::int64_t{-7});
    w.put(std::uint64_t{9});
    w.put(std::string("text"));
    w.put(std::vector<double>{1, 2});
    w.put(std::vector<int>{3});
    w.put(std::vector<std::int64_t>{4});
    w.put(std::vector<std::uint32_t>{5});
    w.put(std::vector<std::uint16_t>{6});
    w.put(std::vector<Vec3>{Vec3(1, 2, 3)});
    w.put(std::vector<Eigen::Vector3i>{Eigen::Vector3i(1, -1, 0)});
    w.put(Vec3(4, 5, 6));
    const std::string good = w.sealed();
    int refused = 0, flips = 0;
    for (std::size_t byte = 0; byte < good.size(); ++byte)
        for (int bit = 0; bit < 8; ++bit) {
            std::string bad = good;
            bad[byte] = static_cast<char>(bad[byte] ^ (1 << bit));
            std::ofstream(dir.path / "f.ckpt", std::ios::binary | std::ios::trunc).write(bad.data(), long(bad.size()));
            ++flips;
            try {
                ArchiveReader r(dir.path / "f.ckpt", "kind-a");
            } catch (const InputError& e) {
                ++refused;
                if (std::string(e.what()).find("f.ckpt") == std::string::npos) FAIL("unnamed file: " << e.what());
            }
        }
    CHECK(flips == int(good.size()) * 8);
    CHECK(refused == flips);  // CRC-32 detects every single-bit error
}

TEST_CASE("Archive: a huge vector length under a valid checksum is refused before any allocation") {
    test::ScratchDir dir("archive_len");
    ArchiveWriter w("kind-a");
    w.put(std::vector<double>{1, 2, 3});
    std::string payload = w.bytes();
    const std::size_t count_at = payload.size() - 3 * sizeof(double) - sizeof(std::uint64_t);
    const std::uint64_t huge = std::uint64_t{1} << 60;
    std::memcpy(payload.data() + count_at, &huge, sizeof huge);
    const std::uint64_t len = payload.size();
    const std::uint32_t crc = archive_crc32(payload.data(), payload.size());
    payload.push_back('Z');
    payload.append(reinterpret_cast<const char*>(&len), sizeof len);
    payload.append(reinterpret_cast<const char*>(&crc), sizeof crc);
    std::ofstream(dir.path / "h.ckpt", std::ios::binary).write(payload.data(), long(payload.size()));
    ArchiveReader r(dir.path / "h.ckpt", "kind-a");
    CHECK_THROWS_WITH(r.get_vector<double>(), Catch::Contains("h.ckpt") && Catch::Contains("truncated vector"));
}

TEST_CASE("Archive: a sizing writer counts exactly the bytes, and a saved file is the sealed bytes") {
    auto write = [](ArchiveWriter& a) {
        a.put(1.5);
        a.put(std::int64_t{-3});
        a.put(std::uint64_t{7});
        a.put(true);
        a.put(std::string("fingerprint"));
        a.put(std::vector<double>{1, 2, 3});
        a.put(std::vector<int>{});
        a.put(std::vector<Vec3>{Vec3(1, 2, 3), Vec3(4, 5, 6)});
        a.put(Vec3(7, 8, 9));
        a.put(std::array<std::uint64_t, 2>{11, 12});
    };
    ArchiveWriter sizing = ArchiveWriter::sizing("kind");
    write(sizing);
    ArchiveWriter a("kind");
    a.reserve(sizing.size());
    write(a);
    CHECK(sizing.size() == a.bytes().size());
    CHECK(sizing.bytes().empty());  // it stores nothing
    CHECK_THROWS_AS(sizing.sealed(), std::logic_error);
    // save() writes the records and the trailer as two parts: the file is sealed()'s bytes.
    test::ScratchDir dir("archive_parts");
    const auto path = dir.path / "a.ckpt";
    a.save(path);
    std::ifstream in(path, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    CHECK(file == a.sealed());
    ArchiveReader r(path, "kind");
    CHECK(r.get_double() == 1.5);
}
