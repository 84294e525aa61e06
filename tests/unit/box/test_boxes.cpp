// Periodic and Lees-Edwards boxes: minimum image, wrapping, offset modulo L at large strain.
#include <catch2/catch.hpp>

#include "edwards/box/LeesEdwardsBox.hpp"
#include "edwards/core/Random.hpp"

using namespace edwards;

TEST_CASE("Periodic minimum image is the nearest of all images") {
    PeriodicBox box(Vec3(3.0, 4.0, 5.0));
    Random rng(3);
    for (int k = 0; k < 1000; ++k) {
        const Vec3 dr(rng.uniform(-9, 9), rng.uniform(-9, 9), rng.uniform(-9, 9));
        const Vec3 m = box.minimum_image(dr);
        for (int a = -3; a <= 3; ++a)
            for (int b = -3; b <= 3; ++b)
                for (int c = -3; c <= 3; ++c)
                    CHECK(m.norm() <= (dr - box.image_shift(a, b, c)).norm() + 1e-12);
    }
}

TEST_CASE("Lees-Edwards minimum image and image shifts") {
    LeesEdwardsBox box(4.0, 0.1);
    box.set_strain(0.37);
    CHECK(box.offset() == Approx(0.37 * 4.0));
    Random rng(5);
    for (int k = 0; k < 1000; ++k) {
        const Vec3 dr(rng.uniform(-6, 6), rng.uniform(-6, 6), rng.uniform(-6, 6));
        const Vec3 m = box.minimum_image(dr);
        double best = 1e9;
        for (int a = -3; a <= 3; ++a)
            for (int b = -3; b <= 3; ++b)
                for (int c = -3; c <= 3; ++c) best = std::min(best, (dr - box.image_shift(a, b, c)).norm());
        // The LE minimum image picks the nearest y image first: within the box half-diagonal it is the nearest.
        if (best < 1.9) CHECK(m.norm() == Approx(best).margin(1e-12));
    }
}

TEST_CASE("Lees-Edwards offset stays exact modulo L after a strain of 1e4") {
    const double L = 7.3, rate = 1e-3, dt = 10.0;
    LeesEdwardsBox box(L, rate);
    const long steps = 1'000'000;  // strain 1e-2 per step, 1e4 in all
    for (long s = 0; s < steps; ++s) box.advance(dt);
    // Reference: one multiplication in long double, reduced modulo L once.
    const long double total = static_cast<long double>(steps) * (rate * dt) * L;
    const double exact = static_cast<double>(std::fmod(total, static_cast<long double>(L)));
    CHECK(box.strain() == Approx(1e4).epsilon(1e-10));
    CHECK(box.offset() >= 0.0);
    CHECK(box.offset() < L);
    // Rounding of 1e6 additions of an O(L) increment: far below 1e-9 L.
    CHECK(std::abs(box.offset() - exact) < 1e-9 * L);
    // An unwrapped offset gamma * L would carry the rounding of gamma (~1e-7 L here).
}

TEST_CASE("A particle crossing the y face gets the position and lab-velocity jump") {
    LeesEdwardsBox box(5.0, 0.2);
    box.set_strain(0.3);  // offset 1.5
    Vec3 x(1.0, 5.25, 2.0);
    Eigen::Vector3i img = Eigen::Vector3i::Zero();
    const Vec3 v_lab_before(0.1 + 0.2 * 5.25, 0, 0);  // peculiar 0.1 + streaming u(y)
    const int ny = box.wrap(x, img);
    CHECK(ny == 1);
    CHECK(x.y() == Approx(0.25));
    CHECK(x.x() == Approx(5.0 - 0.5));  // 1.0 - 1.5 wrapped into [0, 5)
    CHECK(img.y() == 1);
    const Vec3 v_lab_after = v_lab_before + box.velocity_jump(ny);
    // The lab velocity after the jump equals peculiar + u(new y): the peculiar velocity is unchanged.
    CHECK(v_lab_after.x() == Approx(0.1 + 0.2 * x.y()));
}
