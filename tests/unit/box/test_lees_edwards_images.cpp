// LeesEdwardsImages: wrapped positions plus image . box rows retrace the continuous path through the
// sheared lattice, across y faces, x faces and wraps of the offset, with wraps at irregular "builds".
#include <catch2/catch.hpp>

#include <vector>

#include "edwards/box/LeesEdwardsImages.hpp"
#include "edwards/core/Random.hpp"

using namespace edwards;

TEST_CASE("LeesEdwardsImages: unwrapped = wrapped + image . edges is the continuous lattice path") {
    const Vec3 L(3.0, 2.0, 2.5);
    const double rate = 0.9, dt = 0.01;  // the offset advances 0.018 per step: it wraps every ~167 steps
    LeesEdwardsBox box(L, rate);
    box.set_strain(1.3);  // start with an offset already part way
    Random rng(7);
    Particles p;
    std::vector<Vec3> w;  // each particle's own (non-affine) velocity, large enough to cross faces
    for (int i = 0; i < 40; ++i) {
        p.add(Vec3(rng.uniform(0, L.x()), rng.uniform(0, L.y()), rng.uniform(0, L.z())), 0.1, 1.0, 0);
        w.push_back(Vec3(rng.uniform(-3, 3), rng.uniform(-3, 3), rng.uniform(-3, 3)));
    }
    // A few prior builds, before tracking starts: the images it is given are not zero.
    for (int i = 0; i < 40; ++i) p.image[i] = Eigen::Vector3i(i % 3 - 1, i % 5 - 2, i % 2);
    std::vector<Vec3> truth = p.x;  // the path through the lattice, from the positions at start()
    std::size_t builds = 0;
    LeesEdwardsImages images;
    images.start(p, box, builds);

    int wraps = 0, y_crossings = 0;
    double worst = 0;
    for (int step = 1; step <= 2000; ++step) {
        // The engine's motion between builds: positions unwrapped, streaming with the flow at their y.
        for (int i = 0; i < 40; ++i) {
            p.x[i] += dt * (w[i] + Vec3(rate * p.x[i].y(), 0, 0));
            truth[i] += dt * (w[i] + Vec3(rate * truth[i].y(), 0, 0));
        }
        const double before = box.offset();
        box.advance(dt);
        wraps += box.offset() < before;
        if (step % 13 == 0 || step % 31 == 0) {  // a neighbour-list build wraps every particle
            for (int i = 0; i < 40; ++i) y_crossings += box.wrap(p.x[i], p.image[i]) != 0;
            ++builds;
        }
        images.after_step(p, box, builds);
        if (step % 50 == 0) {  // a frame
            const auto n = images.images(p, box);
            const Mat3 edges = box.matrix().transpose();  // rows a, b, c
            for (int i = 0; i < 40; ++i) {
                Vec3 x = p.x[i];
                Eigen::Vector3i j = Eigen::Vector3i::Zero();
                box.wrap(x, j);
                const Vec3 unwrapped = x + edges.transpose() * n[p.id[i]].cast<double>();
                worst = std::max(worst, (unwrapped - truth[i]).norm());
            }
        }
    }
    REQUIRE(wraps >= 10);
    REQUIRE(y_crossings >= 100);
    // Round-off only: the two paths add the same increments to numbers of order 10 L; 1e-9 L is
    // far below any image error (at least min(L) = 2).
    CHECK(worst < 1e-9 * L.x());
}
