// Internal to H5mdTrajectory.cpp and H5Output.cpp: the state of one H5MD particle group.
#pragma once
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "H5Objects.hpp"
#include "edwards/io/H5Output.hpp"

namespace edwards {

struct H5mdTrajectory::Impl {
    hid_t file = H5I_INVALID_HID;  ///< not owned: the H5Output's file
    std::string group;             ///< "particles/<name>"
    std::filesystem::path file_name;  ///< the H5Output's final path, for error messages
    const h5_io::ReducedScale* scale = nullptr;  ///< the H5Output's, set before the first frame
    std::size_t n_particles = 0;
    bool has_velocity = false;
    bool has_image = false;
    bool has_particles = false;  ///< species and radius written
    std::size_t frames = 0;
    std::int64_t last_step = 0;
    bool closed = false;
    h5_io::Handle step, time, position, velocity, image, edges;

    void require_open() const {
        if (closed)
            throw std::logic_error(
                fmt::format("H5mdTrajectory: '{}' used after H5Output::close()", group));
    }

    /// Create the group's datasets for `n` particles (the first append()).
    void create(std::size_t n, bool with_velocity, bool with_image);

    /// Factors from d_L to nm and from t0 to ps; std::logic_error if the scale is not set.
    double nm_per_d_L() const;
    double ps_per_t0() const;

    void release() noexcept {
        velocity.reset();
        image.reset();
        position.reset();
        edges.reset();
        time.reset();
        step.reset();
        closed = true;
    }
};

}  // namespace edwards
