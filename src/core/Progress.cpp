// Progress line implementation.
#include "edwards/core/Progress.hpp"

#include <unistd.h>

#include <fmt/format.h>

namespace edwards {

bool Progress::stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, long total, bool enabled)
    : m_label(std::move(label)), m_total(total), m_enabled(enabled && stderr_is_terminal()),
      m_start(std::chrono::steady_clock::now()), m_last(m_start) {}

Progress::~Progress() { finish(); }

void Progress::update(long step, const std::string& detail) {
    if (!m_enabled) return;
    const auto now = std::chrono::steady_clock::now();
    if (m_printed && now - m_last < std::chrono::milliseconds(500)) return;
    m_last = now;
    const double elapsed = std::chrono::duration<double>(now - m_start).count();
    const double rate = elapsed > 0 ? step / elapsed : 0.0;
    std::string eta = "?";
    if (rate > 0 && m_total > 0) eta = fmt::format("{:.0f} s", (m_total - step) / rate);
    const std::string line = fmt::format("\r{}: {}/{} ({:.3g}/s, {} left) {}", m_label, step, m_total, rate, eta, detail);
    std::fputs(line.c_str(), stderr);
    std::fputs("\x1b[K", stderr);
    std::fflush(stderr);
    m_printed = true;
}

void Progress::finish() {
    if (m_enabled && m_printed) {
        std::fputs("\n", stderr);
        m_printed = false;
    }
}

}  // namespace edwards
