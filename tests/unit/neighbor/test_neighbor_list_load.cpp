// A loaded neighbour list whose indices do not fit the system, or that is not a half list (j >= i), is
// refused before any force pass.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "edwards/core/Error.hpp"
#include "edwards/io/Archive.hpp"
#include "edwards/neighbor/NeighborList.hpp"
#include "support/ScratchDir.hpp"

using namespace edwards;

namespace {
/// The records NeighborList::save writes, for a valid list of 3 particles unless changed.
struct ListRecords {
    std::vector<std::uint32_t> start{0, 2, 3, 3}, j{1, 2, 2};
    std::vector<std::uint16_t> img{ImageTable::zero_index, ImageTable::zero_index, ImageTable::zero_index};
    std::vector<Vec3> x_build{Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};

    std::string load_error(const test::ScratchDir& dir, std::size_t n = 3) const {
        ArchiveWriter w("list");
        w.put(true);
        w.put(std::int64_t{1});
        w.put(0.5);
        w.put(start);
        w.put(j);
        w.put(img);
        w.put(x_build);
        w.put(Vec3(3, 3, 3));
        w.put(0.0);
        w.put(0.0);
        w.save(dir.path / "list.ckpt");
        ArchiveReader r(dir.path / "list.ckpt", "list");
        NeighborList list(0.2);
        try {
            list.load(r, n);
        } catch (const InputError& e) {
            return e.what();
        }
        return "";
    }
};
}  // namespace

TEST_CASE("NeighborList::load: a pair index, image index, row start or size out of range is refused") {
    test::ScratchDir dir("list_load");
    const ListRecords good;
    CHECK(good.load_error(dir).empty());
    ListRecords bad_j = good;
    bad_j.j[1] = 7;  // names particle 7 of 3: the segfault of a corrupted checkpoint, before the checks
    CHECK_THAT(bad_j.load_error(dir), Catch::Contains("list.ckpt") && Catch::Contains("pair 1 names particle 7 of 3"));
    ListRecords bad_img = good;
    bad_img.img[0] = ImageTable::count;
    CHECK_THAT(bad_img.load_error(dir), Catch::Contains("image index"));
    ListRecords bad_rows = good;
    bad_rows.start = {0, 3, 2, 3};
    CHECK_THAT(bad_rows.load_error(dir), Catch::Contains("row 1 starts after row 2"));
    ListRecords bad_end = good;
    bad_end.start.back() = 5;
    CHECK_THAT(bad_end.load_error(dir), Catch::Contains("rows end at 5 for 3 pairs"));
    CHECK_THAT(good.load_error(dir, 4), Catch::Contains("for N = 4"));  // a list of another system
}

TEST_CASE("NeighborList::load: a pair below the diagonal (j < i) is refused, since the H F pass needs a half list") {
    test::ScratchDir dir("list_load_half");
    ListRecords lower;
    lower.j[2] = 0;  // row 1 names particle 0: in range, but the row-by-row H F pass would misplace its term
    CHECK_THAT(lower.load_error(dir),
               Catch::Contains("list.ckpt") && Catch::Contains("pair 2 of row 1 names particle 0"));
    ListRecords self;
    self.j[2] = 1;  // j == i: a particle and one of its own images, allowed
    CHECK(self.load_error(dir).empty());
}
