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
    std::string length_unit = "d_L";
    std::string time_unit = "t0";
    std::string velocity_unit = "d_L/t0";
    std::size_t n_particles = 0;
    bool has_velocity = false;
    std::size_t frames = 0;
    std::int64_t last_step = 0;
    bool closed = false;
    h5_io::Handle step, time, position, velocity, edges;

    void require_open() const {
        if (closed)
            throw std::logic_error(
                fmt::format("H5mdTrajectory: '{}' used after H5Output::close()", group));
    }

    /// Create the group's datasets for `n` particles (the first append()).
    void create(std::size_t n, bool with_velocity);

    /// (Re)write the `unit` attributes, if the datasets exist.
    void write_units();

    void release() noexcept {
        velocity.reset();
        position.reset();
        edges.reset();
        time.reset();
        step.reset();
        closed = true;
    }
};

}  // namespace edwards
