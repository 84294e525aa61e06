// Tracer CSV reader: header and value checks with file, line and column in every message.
#include "edwards/analysis/TracerCsv.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <unordered_map>

#include "edwards/core/Error.hpp"

namespace edwards {

namespace {

std::string trim(std::string_view s) {
    std::size_t a = 0, b = s.size();
    while (a < b && (s[a] == ' ' || s[a] == '\t')) ++a;
    while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
    s = s.substr(a, b - a);
    if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
    return std::string(s);
}

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = line.find(',', start);
        out.push_back(trim(std::string_view(line).substr(
            start, comma == std::string::npos ? std::string::npos : comma - start)));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return out;
}

std::string lower(std::string s) {
    for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

bool skippable(const std::string& line) {
    for (char c : line) {
        if (c == ' ' || c == '\t' || c == '\r') continue;
        return c == '#';
    }
    return true;  // blank
}

struct Row {
    double t;
    double z;
    std::size_t line;
};

void check_options(const TracerCsvOptions& o) {
    if (o.min_samples < 2)
        throw InputError(fmt::format("tracer CSV: min_samples must be >= 2, got {}", o.min_samples));
    if (o.frame_interval && !(*o.frame_interval > 0 && std::isfinite(*o.frame_interval)))
        throw InputError(fmt::format("tracer CSV: the frame interval must be a finite number > 0 s, got {}",
                                     *o.frame_interval));
    if (!(o.grid_tolerance > 0 && o.grid_tolerance < 0.5))
        throw InputError(
            fmt::format("tracer CSV: grid_tolerance must be in (0, 0.5), got {}", o.grid_tolerance));
}

/// Where each role sits in the header (-1: absent).
struct Columns {
    int particle = -1, t = -1, frame = -1, z = -1, x = -1, y = -1;
    bool frames() const { return frame >= 0; }
    int time() const { return frames() ? frame : t; }
};

/// The file being read: its name, header and column roles, and the current line number.
struct CsvLayout {
    const std::string& source;
    std::vector<std::string> header;
    std::size_t header_line = 0;
    std::size_t line_no = 0;
    Columns columns;

    const std::string& name(int col) const { return header[static_cast<std::size_t>(col)]; }
};

/// Reads up to the first line that is not blank or a comment and splits it into the header.
void read_header(std::istream& in, CsvLayout& csv) {
    std::string line;
    while (std::getline(in, line)) {
        ++csv.line_no;
        if (skippable(line)) continue;
        csv.header = split(line);
        csv.header_line = csv.line_no;
        break;
    }
    if (csv.header.empty())
        throw InputError(fmt::format("{}: no header line (the file is empty or only comments)", csv.source));
}

/// Gives each header field its role (or lists it as ignored); rejects empty and repeated names.
void assign_columns(CsvLayout& csv, TracerCsvData& data) {
    Columns& c = csv.columns;
    const std::vector<std::string>& header = csv.header;
    for (std::size_t k = 0; k < header.size(); ++k) {
        const std::string name = lower(header[k]);
        int* role = name == "particle" ? &c.particle
                    : name == "t"      ? &c.t
                    : name == "frame"  ? &c.frame
                    : name == "z"      ? &c.z
                    : name == "x"      ? &c.x
                    : name == "y"      ? &c.y
                                       : nullptr;
        if (name.empty())
            throw InputError(
                fmt::format("{}:{}: header field {} is empty", csv.source, csv.header_line, k + 1));
        for (std::size_t j = 0; j < k; ++j)
            if (lower(header[j]) == name)
                throw InputError(fmt::format("{}:{}: column '{}' appears twice in the header", csv.source,
                                             csv.header_line, header[k]));
        if (role)
            *role = static_cast<int>(k);
        else
            data.ignored_columns.push_back(header[k]);
    }
}

/// The required columns are there, with one time column, and x and y together.
void check_columns(const CsvLayout& csv, const TracerCsvOptions& o) {
    const Columns& c = csv.columns;
    const std::string& source = csv.source;
    const std::size_t header_line = csv.header_line;
    const std::string have = fmt::format("{}", fmt::join(csv.header, ", "));
    auto missing = [&](const char* what) {
        return InputError(
            fmt::format("{}:{}: missing column {} (the header has: {}); required: particle, t (or frame "
                        "with --frame-interval), z",
                        source, header_line, what, have));
    };
    if (c.particle < 0) throw missing("'particle'");
    if (c.z < 0) throw missing("'z'");
    if (c.t < 0 && c.frame < 0) throw missing("'t' (or 'frame')");
    if (c.t >= 0 && c.frame >= 0)
        throw InputError(fmt::format("{}:{}: the header has both 't' and 'frame'; give one time column",
                                     source, header_line));
    if ((c.x >= 0) != (c.y >= 0))
        throw InputError(fmt::format("{}:{}: column '{}' without '{}': x and y go together (both optional)",
                                     source, header_line, c.x >= 0 ? "x" : "y", c.x >= 0 ? "y" : "x"));
    if (c.frames() && !o.frame_interval)
        throw InputError(fmt::format(
            "{}:{}: column 'frame' needs the frame interval: give --frame-interval S", source, header_line));
}

/// The value of field `text` in column `col` on line `ln`: a finite number (a leading '+' allowed).
double number(const CsvLayout& csv, const std::string& text, int col, std::size_t ln) {
    const std::string& source = csv.source;
    const std::string& name = csv.name(col);
    if (text.empty()) throw InputError(fmt::format("{}:{}: column '{}': empty value", source, ln, name));
    const char* first = text.data();
    const char* last = text.data() + text.size();
    if (*first == '+') ++first;
    double x = 0;
    const auto [ptr, ec] = std::from_chars(first, last, x);
    if (ec != std::errc() || ptr != last)
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not a number", source, ln, name, text));
    if (std::isnan(x))
        throw InputError(
            fmt::format("{}:{}: column '{}': NaN is not allowed (leave the row out for a missing "
                        "sample)",
                        source, ln, name));
    if (!std::isfinite(x))
        throw InputError(fmt::format("{}:{}: column '{}': '{}' is not finite", source, ln, name, text));
    return x;
}

/// The data rows, grouped by particle in order of first appearance (data.ids), each particle's
/// times increasing.
std::vector<std::vector<Row>> read_rows(std::istream& in, CsvLayout& csv, TracerCsvData& data) {
    const Columns& c = csv.columns;
    const std::string& source = csv.source;
    const bool frames = c.frames();
    const int col_time = c.time();
    auto field = [](const std::vector<std::string>& f, int col) -> const std::string& {
        return f[static_cast<std::size_t>(col)];
    };
    std::unordered_map<std::string, std::size_t> index;
    std::vector<std::vector<Row>> rows;
    std::string line;
    while (std::getline(in, line)) {
        const std::size_t line_no = ++csv.line_no;
        if (skippable(line)) continue;
        const std::vector<std::string> f = split(line);
        if (f.size() != csv.header.size())
            throw InputError(fmt::format("{}:{}: {} field{}, but the header (line {}) has {} columns", source,
                                         line_no, f.size(), f.size() == 1 ? "" : "s", csv.header_line,
                                         csv.header.size()));
        const std::string& id = field(f, c.particle);
        if (id.empty())
            throw InputError(fmt::format("{}:{}: column '{}': empty particle label", source, line_no,
                                         csv.name(c.particle)));
        double t = number(csv, field(f, col_time), col_time, line_no);
        if (frames) {
            if (t < 0 || t != std::floor(t))
                throw InputError(
                    fmt::format("{}:{}: column '{}': '{}' is not a frame number (an integer >= 0)", source,
                                line_no, csv.name(c.frame), field(f, c.frame)));
        }
        const double z = number(csv, field(f, c.z), c.z, line_no);
        if (data.has_xy) {
            number(csv, field(f, c.x), c.x, line_no);
            number(csv, field(f, c.y), c.y, line_no);
        }
        auto [it, inserted] = index.try_emplace(id, rows.size());
        if (inserted) {
            rows.emplace_back();
            data.ids.push_back(id);
        }
        std::vector<Row>& r = rows[it->second];
        if (!r.empty() && !(t > r.back().t))
            throw InputError(
                fmt::format("{}:{}: column '{}': {} {} of particle '{}' is not after {} (line {}); times "
                            "within a particle must increase",
                            source, line_no, csv.name(col_time), frames ? "frame" : "time", t, id, r.back().t,
                            r.back().line));
        r.push_back({t, z, line_no});
        ++data.total_rows;
    }
    return rows;
}

/// At least one row, min_samples rows per particle and 2 particles.
void check_row_counts(const std::vector<std::vector<Row>>& rows, const CsvLayout& csv,
                      const TracerCsvData& data, const TracerCsvOptions& o) {
    const std::string& source = csv.source;
    if (rows.empty())
        throw InputError(fmt::format("{}: no data rows after the header (line {})", source, csv.header_line));
    for (std::size_t i = 0; i < rows.size(); ++i)
        if (rows[i].size() < o.min_samples)
            throw InputError(
                fmt::format("{}: particle '{}' (lines {}-{}) has {} sample{}; at least {} are needed (drop "
                            "it or lower --min-samples)",
                            source, data.ids[i], rows[i].front().line, rows[i].back().line, rows[i].size(),
                            rows[i].size() == 1 ? "" : "s", o.min_samples));
    if (rows.size() < 2)
        throw InputError(
            fmt::format("{}: 1 particle found ('{}'); at least 2 tracers are needed (errors come from a "
                        "bootstrap over tracers)",
                        source, data.ids.front()));
}

/// The median step between consecutive rows of a particle [s].
double median_step(const std::vector<std::vector<Row>>& rows) {
    std::vector<double> steps;
    for (const auto& r : rows)
        for (std::size_t k = 1; k < r.size(); ++k) steps.push_back(r[k].t - r[k - 1].t);
    std::nth_element(steps.begin(), steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2),
                     steps.end());
    return steps[steps.size() / 2];
}

/// Each row's sampling point: round(step / dt) after the previous row of its particle (frames:
/// the frame step); every step within grid_tolerance of a whole number >= 1.
std::vector<std::vector<std::size_t>> grid_points(const std::vector<std::vector<Row>>& rows, double dt,
                                                  bool frames, const CsvLayout& csv,
                                                  const TracerCsvData& data, const TracerCsvOptions& o) {
    // The trajectories are stored on the grid, gaps included: past this many points in all, the gaps
    // and not the data would fill the memory (800 MB); and a step this long would not fit an index
    // (found by fuzz_tracer_csv: a time of 1e80 s, cast to size_t).
    constexpr double max_grid_points = 1e8;
    double grid_points_in_all = 0;
    std::vector<std::vector<std::size_t>> grid(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::vector<Row>& r = rows[i];
        std::vector<std::size_t>& k = grid[i];
        k.assign(r.size(), 0);
        for (std::size_t j = 1; j < r.size(); ++j) {
            const double step = frames ? r[j].t - r[j - 1].t : (r[j].t - r[j - 1].t) / dt;
            const double whole = std::round(step);
            if (whole < 1 || std::abs(step - whole) > o.grid_tolerance)
                throw InputError(
                    fmt::format("{}:{}: column 't': time {} s of particle '{}' is off the uniform grid: the "
                                "step from line {} "
                                "(t = {} s) is {:.4g} dt, dt = {:.9g} s{}; times must be uniformly sampled "
                                "within {} dt (gaps "
                                "are fine)",
                                csv.source, r[j].line, r[j].t, data.ids[i], r[j - 1].line, r[j - 1].t, step,
                                dt, data.dt_inferred ? " (the median step)" : "", o.grid_tolerance));
            if (!(grid_points_in_all + static_cast<double>(k[j - 1]) + whole < max_grid_points))
                throw InputError(fmt::format(
                    "{}:{}: column '{}': the tracks span more than {:.0e} sampling intervals in all (particle "
                    "'{}' reaches {:.4g} dt here, after line {}); the trajectories are stored with their gaps, "
                    "so split the file or drop the outlying rows",
                    csv.source, r[j].line, data.time_column, max_grid_points, data.ids[i],
                    static_cast<double>(k[j - 1]) + whole, r[j - 1].line));
            k[j] = k[j - 1] + static_cast<std::size_t>(whole);
        }
        grid_points_in_all += static_cast<double>(k.back()) + 1;
    }
    return grid;
}

/// dt refined by least squares of t against the grid points (each particle with its own time
/// offset); `dt` itself if the fit is degenerate.
double fitted_interval(const std::vector<std::vector<Row>>& rows,
                       const std::vector<std::vector<std::size_t>>& grid, double dt) {
    double sxy = 0, sxx = 0;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::vector<Row>& r = rows[i];
        double kb = 0, tb = 0;
        for (std::size_t j = 0; j < r.size(); ++j) {
            kb += static_cast<double>(grid[i][j]) / static_cast<double>(r.size());
            tb += r[j].t / static_cast<double>(r.size());
        }
        for (std::size_t j = 0; j < r.size(); ++j) {
            sxy += (static_cast<double>(grid[i][j]) - kb) * (r[j].t - tb);
            sxx += (static_cast<double>(grid[i][j]) - kb) * (static_cast<double>(grid[i][j]) - kb);
        }
    }
    if (sxx > 0 && sxy > 0) dt = sxy / sxx;
    return dt;
}

/// The trajectories on the grid (NaN where a particle has no row) and where each came from.
void fill_trajectories(const std::vector<std::vector<Row>>& rows,
                       const std::vector<std::vector<std::size_t>>& grid, double dt, bool frames,
                       TracerCsvData& data) {
    TrajectorySet& set = data.trajectories;
    set.dt = dt;
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::vector<Row>& r = rows[i];
        const std::vector<std::size_t>& k = grid[i];
        std::vector<double> z(k.back() + 1, NAN);
        for (std::size_t j = 0; j < r.size(); ++j) z[k[j]] = r[j].z;
        data.missing_samples += z.size() - r.size();
        set.z.push_back(std::move(z));
        data.t_start.push_back(frames ? r.front().t * dt : r.front().t);
        data.first_line.push_back(r.front().line);
        data.last_line.push_back(r.back().line);
        data.n_rows.push_back(r.size());
    }
}

}  // namespace

TracerCsvData parse_tracer_csv(std::istream& in, const std::string& source, const TracerCsvOptions& o) {
    check_options(o);
    TracerCsvData data;
    CsvLayout csv{source, {}, 0, 0, {}};
    read_header(in, csv);
    assign_columns(csv, data);
    check_columns(csv, o);
    const bool frames = csv.columns.frames();
    data.time_column = frames ? "frame" : "t";
    data.has_xy = csv.columns.x >= 0;

    const std::vector<std::vector<Row>> rows = read_rows(in, csv, data);
    check_row_counts(rows, csv, data, o);

    // Sampling interval and grid. Frames are the grid. Times are placed on it step by step: a row is
    // round(step / dt) sampling points after the previous row of its particle, and every step must
    // be within grid_tolerance of a whole number >= 1 of dt (uniform sampling is a local property,
    // so a slightly fast camera clock cannot walk a long track off the grid). Without
    // --frame-interval, dt is the median step, then refined by least squares over all rows (each
    // particle with its own time offset).
    double dt = 0;
    if (o.frame_interval) {
        dt = *o.frame_interval;
    } else {
        dt = median_step(rows);
        data.dt_inferred = true;
    }
    const std::vector<std::vector<std::size_t>> grid = grid_points(rows, dt, frames, csv, data, o);
    if (data.dt_inferred) dt = fitted_interval(rows, grid, dt);
    fill_trajectories(rows, grid, dt, frames, data);
    return data;
}

TracerCsvData read_tracer_csv(const std::filesystem::path& path, const TracerCsvOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(fmt::format("{}: cannot open the file", path.string()));
    return parse_tracer_csv(in, path.string(), options);
}

}  // namespace edwards
