// Run configuration: the key table, TOML and --set parsing, validation and printing.
#include "io/config.hpp"

#include <toml++/toml.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>
#include <type_traits>

namespace cylpack {
namespace {

constexpr double infinity = std::numeric_limits<double>::infinity();

// Fields of Config reached through two member pointers, so each table row names its field once.
template <auto section, auto member>
constexpr auto field() {
    using T = std::remove_cvref_t<decltype(std::declval<Config&>().*section.*member)>;
    return Field{FieldAccess<T>{[](Config& c) -> T& { return (c.*section).*member; },
                                [](const Config& c) -> const T& { return (c.*section).*member; }}};
}

constexpr NumericRange positive{0.0, infinity, true, false};
constexpr NumericRange non_negative{0.0, infinity, false, false};
constexpr NumericRange unbounded{};
constexpr NumericRange aspect_ratio_range{0.05, 20.0, false, false};
constexpr NumericRange poisson_range{-1.0, 0.5, true, true};
constexpr NumericRange overlap_limit_range{0.0, 1.0, true, false};
constexpr NumericRange damping_fraction_range{0.0, 1.0, false, true};
constexpr NumericRange unit_interval_range{0.0, 1.0, false, false};

using C = Config;
using P = ParticleConfig;
using M = MaterialConfig;
using B = BoxConfig;
using K = ContainerConfig;
using R = RunConfig;
using I = InsertionConfig;
using S = SettlingConfig;
using O = OutputConfig;

// The values of output.vtk_encoding, as io::vtk_encoding_name spells them (checked by the tests).
constexpr std::string_view vtk_encoding_choices[] = {"binary", "ascii"};

// The values of container.shape, as walls/container.cpp spells them (checked by the tests).
constexpr std::string_view container_shape_choices[] = {"periodic_box", "box", "tube"};

// The table of every key, in the order `cylpack config` prints them.
const std::array key_table{
    KeyDescriptor{"particles.count", "-", "Number of cylinders poured", positive, "",
                  field<&C::particles, &P::count>()},
    KeyDescriptor{"particles.aspect_ratio", "-",
                  "Aspect ratio L/D, from flat disks (< 1) to rods (> 1)", aspect_ratio_range,
                  "the shapes cylpack accepts (the paper studies 0.15-5.5)",
                  field<&C::particles, &P::aspect_ratio>()},
    KeyDescriptor{"particles.equivalent_diameter", "m",
                  "Volume-equivalent size d_p: V = pi d_p^3/4, D = d_p (L/D)^(-1/3), L = D (L/D)",
                  positive, "", field<&C::particles, &P::equivalent_diameter>()},
    KeyDescriptor{"particles.density", "kg/m^3", "Particle density rho_p", positive, "",
                  field<&C::particles, &P::density>()},

    KeyDescriptor{"material.youngs_modulus", "Pa", "Young's modulus E of particles and bottom wall",
                  positive, "", field<&C::material, &M::youngs_modulus>()},
    KeyDescriptor{"material.poisson_ratio", "-", "Poisson's ratio nu of particles and bottom wall",
                  poisson_range, "the elastic moduli E* and G* need -1 < nu < 0.5",
                  field<&C::material, &M::poisson_ratio>()},
    KeyDescriptor{"material.sliding_friction", "-",
                  "Sliding friction coefficient mu_s (Coulomb limit, eq. 4)", non_negative, "",
                  field<&C::material, &M::sliding_friction>()},
    KeyDescriptor{"material.rolling_friction", "-",
                  "Rolling friction coefficient mu_r (eq. 5: M_r = mu_r F_n r_c)", non_negative, "",
                  field<&C::material, &M::rolling_friction>()},
    KeyDescriptor{"material.normal_damping", "-", "Normal damping ratio mu_n (eq. 3)", non_negative,
                  "", field<&C::material, &M::normal_damping>()},
    KeyDescriptor{"material.tangential_damping", "-", "Tangential damping ratio mu_t (eq. 4)",
                  non_negative, "", field<&C::material, &M::tangential_damping>()},
    KeyDescriptor{"material.flat_smoothing", "-",
                  "Energy-consistent contact (docs/contact_point.md): kappa > 0 makes forces and "
                  "torques derive from one potential, a face acting as a shallow dome within the "
                  "tilt kappa overlap / (2R) of lying flat and a band as a shallow barrel within "
                  "kappa overlap / L; 1 is the tested value. 0 = the contact-section point of "
                  "earlier versions (not energy-consistent: undamped contacts gain energy)",
                  unit_interval_range, "the depth's fixed point is unique up to 1",
                  field<&C::material, &M::flat_smoothing>()},

    KeyDescriptor{"box.width_x", "m",
                  "Box width along x (periodic for container.shape = periodic_box)", positive, "",
                  field<&C::box, &B::width_x>()},
    KeyDescriptor{"box.width_y", "m",
                  "Box width along y (periodic for container.shape = periodic_box)", positive, "",
                  field<&C::box, &B::width_y>()},
    KeyDescriptor{"box.height", "m", "Box height above the bottom wall at z = 0", positive, "",
                  field<&C::box, &B::height>()},

    KeyDescriptor{"container.shape", "-",
                  "Walls around the box: \"periodic_box\" = the paper's box, periodic in x and y "
                  "with the floor at z = 0; \"box\" = the same box closed by four flat side walls "
                  "at x = 0, x = box.width_x, y = 0 and y = box.width_y (not periodic); "
                  "\"tube\" = a vertical tube of inner diameter container.diameter on the floor, "
                  "its axis at the box's centre in x and y (not periodic). Walls are of the "
                  "particles' material",
                  unbounded, "", field<&C::container, &K::shape>(), container_shape_choices},
    KeyDescriptor{"container.diameter", "m",
                  "Inner diameter of the tube (container.shape = \"tube\"), at least twice the "
                  "particle's diameter D and at most the smaller box width; 0 = the smaller box "
                  "width (the tube inscribed in the box); unused for the other shapes",
                  non_negative, "", field<&C::container, &K::diameter>()},

    KeyDescriptor{"run.seed", "-", "Seed of the random insertion; the same seed gives the same run",
                  non_negative, "", field<&C::run, &R::seed>()},
    KeyDescriptor{"run.time_step", "s",
                  "Time step; 0 = automatic, from the Rayleigh and Hertz times", non_negative, "",
                  field<&C::run, &R::time_step>()},
    KeyDescriptor{"run.max_time", "s", "Simulated time after which the run stops if not settled",
                  positive, "", field<&C::run, &R::max_time>()},
    KeyDescriptor{"run.max_steps", "-", "Steps after which the run stops; 0 = unlimited",
                  non_negative, "", field<&C::run, &R::max_steps>()},
    KeyDescriptor{"run.threads", "-", "Worker threads; 0 = all cores", non_negative, "",
                  field<&C::run, &R::threads>()},
    KeyDescriptor{"run.checkpoint_interval", "s",
                  "Simulated time between checkpoints for --resume; 0 = none", non_negative, "",
                  field<&C::run, &R::checkpoint_interval>()},
    KeyDescriptor{"run.overlap_limit", "-",
                  "Overlap, as a fraction of the smallest particle dimension, beyond which the run "
                  "stops as a runaway. Impacts are deep with the soft Table 2 material: a 2 m drop "
                  "(6.3 m/s) gives a Hertz overlap of about 0.2 d_p at L/D = 1 and up to half the "
                  "thickness of a thin disk; the start-up line prints it",
                  overlap_limit_range, "it is a fraction of the smallest particle dimension",
                  field<&C::run, &R::overlap_limit>()},

    KeyDescriptor{"insertion.initial_speed", "m/s",
                  "Initial speeds are uniform in [0, initial_speed], random direction",
                  non_negative, "", field<&C::insertion, &I::initial_speed>()},
    KeyDescriptor{"insertion.fill_bottom", "m",
                  "Particles are inserted between this height and box.height", non_negative, "",
                  field<&C::insertion, &I::fill_bottom>()},

    KeyDescriptor{
        "settling.kinetic_energy_threshold", "-",
        "Mean kinetic energy per particle, in units of m g d_p, below which it is settled",
        positive, "", field<&C::settling, &S::kinetic_energy_threshold>()},
    KeyDescriptor{"settling.hold_time", "s",
                  "Simulated time the energy must stay below the threshold", non_negative, "",
                  field<&C::settling, &S::hold_time>()},
    KeyDescriptor{
        "settling.local_damping", "-",
        "Local non-viscous damping alpha (Cundall; Yade's NewtonIntegrator damping): once "
        "the bed has formed (below damping_onset), each component of a particle's force "
        "and torque loses alpha times its magnitude against its velocity. It damps the "
        "bed's slow elastic ringing and so halves a pour; measured on the packing: <CN> "
        "0.2-0.6 % lower, density, chi and contact fractions unchanged "
        "(docs/settling.md); 0 = contact damping alone",
        damping_fraction_range, "it removes that fraction of the force (1 would cancel it)",
        field<&C::settling, &S::local_damping>()},
    KeyDescriptor{"settling.damping_onset", "-",
                  "Windowed mean kinetic energy per particle, in units of m g d_p, below which "
                  "local_damping acts (above it, during the pour, it is off)",
                  positive, "", field<&C::settling, &S::damping_onset>()},

    KeyDescriptor{"output.directory", "-",
                  "Run directory; empty = runs/<timestamp> (--out overrides)", unbounded, "",
                  field<&C::output, &O::directory>()},
    KeyDescriptor{"output.vtk_frames", "-", "Write VTK frames of the particles for ParaView",
                  unbounded, "", field<&C::output, &O::vtk_frames>()},
    KeyDescriptor{"output.vtk_encoding", "-",
                  "Encoding of the VTK files (frames and surfaces): \"binary\" = zlib-compressed "
                  "raw binary appended data, as ParaView writes them, 3 (frames) to 6 (surfaces) "
                  "times smaller; \"ascii\" = text that any XML parser reads and a diff compares",
                  unbounded, "", field<&C::output, &O::vtk_encoding>(), vtk_encoding_choices},
    KeyDescriptor{"output.frame_interval", "s", "Simulated time between VTK frames", positive, "",
                  field<&C::output, &O::frame_interval>()},
    KeyDescriptor{"output.surface_mesh", "-",
                  "Also write the settled packing as triangulated cylinder surfaces (VTK)",
                  unbounded, "", field<&C::output, &O::surface_mesh>()},
    KeyDescriptor{"output.analysis", "-", "Analyse the packing when the run ends (cylpack analyze)",
                  unbounded, "", field<&C::output, &O::analysis>()},
    KeyDescriptor{"output.report", "-", "Plot and render it when the run ends (cylpack report)",
                  unbounded, "", field<&C::output, &O::report>()},
};

struct TableDescriptor {
    std::string_view name;
    std::string_view meaning;
};

// Tables in printing order; each key's table must be one of these (checked by the tests).
constexpr std::array table_list{
    TableDescriptor{
        "particles",
        "Mono-sized, mono-shaped cylinders of equal volume (paper section 3, Table 2)."},
    TableDescriptor{"material",
                    "Hertz-Mindlin contact with rolling friction (paper eqs. 3-5); the bottom wall "
                    "is alike."},
    TableDescriptor{"box",
                    "Rectangular box, flat bottom wall at z = 0, no lid; periodic in x and y or "
                    "closed by side walls ([container])."},
    TableDescriptor{"container", "The walls around the box; box.height is the fill height."},
    TableDescriptor{"run",
                    "The run ends when the bed has settled, or at run.max_time or run.max_steps."},
    TableDescriptor{"insertion", "Random non-overlapping positions, random axis orientations."},
    TableDescriptor{
        "settling",
        "Settled: mean kinetic energy per particle below the threshold for hold_time; local "
        "damping once the bed has formed."},
    TableDescriptor{"output", "What a run writes into its directory."},
};

// ---------------------------------------------------------------------------------------------
// Formatting

// Shortest text that reads back to the same double, always spelled as a TOML float.
std::string format_real(double value) {
    if (std::isnan(value)) return "nan";
    if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
    std::array<char, 64> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    std::string text(buffer.data(), result.ptr);
    const auto e = text.find('e');
    std::string mantissa = text.substr(0, e);
    if (mantissa.find('.') == std::string::npos) mantissa += ".0";
    if (e == std::string::npos) return mantissa;
    // "1e+07" -> "1.0e7", "1e-05" -> "1.0e-5": TOML accepts both, people read the second.
    std::string exponent = text.substr(e + 1);
    const bool negative = exponent.front() == '-';
    if (exponent.front() == '+' || exponent.front() == '-') exponent.erase(0, 1);
    exponent.erase(0, std::min(exponent.find_first_not_of('0'), exponent.size() - 1));
    return mantissa + "e" + (negative ? "-" : "") + exponent;
}

// A number for a message: short, not necessarily exact.
std::string format_approx(double value) {
    std::array<char, 32> buffer{};
    std::snprintf(buffer.data(), buffer.size(), "%.6g", value);
    return buffer.data();
}

// Shortest exact form without a forced ".0", as a user would write the value in a message.
std::string format_plain(double value) {
    std::array<char, 64> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
}

std::string toml_string(std::string_view text) {
    std::string out = "\"";
    for (const char ch : text) {
        switch (ch) {
            case '"':
                out += "\\\"";
                break;
            case '\\':
                out += "\\\\";
                break;
            case '\b':
                out += "\\b";
                break;
            case '\t':
                out += "\\t";
                break;
            case '\n':
                out += "\\n";
                break;
            case '\f':
                out += "\\f";
                break;
            case '\r':
                out += "\\r";
                break;
            default:
                if (static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f) {
                    std::array<char, 8> escape{};
                    std::snprintf(escape.data(), escape.size(), "\\u%04x",
                                  static_cast<unsigned>(static_cast<unsigned char>(ch)));
                    out += escape.data();
                } else {
                    out += ch;
                }
        }
    }
    return out + "\"";
}

std::string toml_value(const KeyDescriptor& key, const Config& config) {
    return std::visit(
        [&config](const auto& access) -> std::string {
            using T = std::remove_cvref_t<decltype(access.read(config))>;
            const T& value = access.read(config);
            if constexpr (std::is_same_v<T, std::int64_t>) return std::to_string(value);
            if constexpr (std::is_same_v<T, double>) return format_real(value);
            if constexpr (std::is_same_v<T, bool>) return value ? "true" : "false";
            if constexpr (std::is_same_v<T, std::string>) return toml_string(value);
        },
        key.field);
}

// The value as a message shows it: numbers as written, strings quoted.
std::string message_value(const KeyDescriptor& key, const Config& config) {
    if (const auto* real = std::get_if<FieldAccess<double>>(&key.field)) {
        return format_plain(real->read(config));
    }
    return toml_value(key, config);
}

// What a TOML node holds, for "expected X, got Y".
std::string describe_node(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::string:
            return "string " + toml_string(node.as_string()->get());
        case toml::node_type::integer:
            return "integer " + std::to_string(node.as_integer()->get());
        case toml::node_type::floating_point:
            return "floating-point number " + format_plain(node.as_floating_point()->get());
        case toml::node_type::boolean:
            return std::string("boolean ") + (node.as_boolean()->get() ? "true" : "false");
        case toml::node_type::array:
            return "an array";
        case toml::node_type::table:
            return "a table";
        case toml::node_type::date:
            return "a date";
        case toml::node_type::time:
            return "a time";
        case toml::node_type::date_time:
            return "a date-time";
        default:
            return "nothing";
    }
}

// "> 0", or "in [0.05, 20]" for an interval, to follow "must be".
std::string range_text(const NumericRange& range) {
    const std::string text = range.describe();
    return (text.front() == '[' || text.front() == '(' ? "in " : "") + text;
}

// "\"binary\" or \"ascii\"": the allowed values of a string key, as TOML strings.
std::string choices_text(std::span<const std::string_view> choices) {
    std::string text;
    for (std::size_t k = 0; k < choices.size(); ++k) {
        if (k > 0) text += k + 1 == choices.size() ? " or " : ", ";
        text += toml_string(choices[k]);
    }
    return text;
}

std::string article(std::string_view type_name) {
    return (type_name.front() == 'i' ? "an " : "a ") + std::string(type_name);
}

// ---------------------------------------------------------------------------------------------
// Suggestions for unknown names

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> previous(b.size() + 1);
    std::vector<std::size_t> current(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t substitution = previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1, substitution});
        }
        std::swap(previous, current);
    }
    return previous[b.size()];
}

// Typos are a few edits away; longer names tolerate more of them.
std::size_t tolerated_edits(std::string_view name) {
    return std::clamp<std::size_t>(name.size() / 3, 1, 3);
}

// The known key nearest to an unknown "table.name" (or bare "name"), if it is near enough: by edit
// distance of the names (or of the unknown name and "table_name"), one more when the table
// differs, or a name the unknown one begins.
std::optional<std::string_view> suggest_key(std::string_view unknown) {
    const auto dot = unknown.rfind('.');
    const std::string_view table = dot == std::string_view::npos ? "" : unknown.substr(0, dot);
    const std::string_view name = dot == std::string_view::npos ? unknown : unknown.substr(dot + 1);
    std::optional<std::string_view> best;
    std::size_t best_score = tolerated_edits(name) + 1;
    for (const auto& key : key_table) {
        const std::size_t table_penalty = key.table() == table ? 0 : 1;
        std::size_t score = edit_distance(name, key.name()) + table_penalty;
        // The table folded into the name: "run.particle_count" for particles.count.
        const std::string folded = std::string(key.table()) + "_" + std::string(key.name());
        score = std::min(score, edit_distance(name, folded) + table_penalty);
        if (name.size() >= 4 && key.name().starts_with(name))
            score = std::min<std::size_t>(score, 1);
        if (score < best_score) {
            best_score = score;
            best = key.key;
        }
    }
    return best;
}

std::optional<std::string_view> suggest_table(std::string_view unknown) {
    std::optional<std::string_view> best;
    std::size_t best_score = tolerated_edits(unknown) + 1;
    for (const auto& table : table_list) {
        const std::size_t score = edit_distance(unknown, table.name);
        if (score < best_score) {
            best_score = score;
            best = table.name;
        }
    }
    return best;
}

std::string did_you_mean(std::optional<std::string_view> suggestion) {
    return suggestion ? "; did you mean '" + std::string(*suggestion) + "'?" : "";
}

// ---------------------------------------------------------------------------------------------
// Loading

// Where each key got its value ("case.toml:3:9", "--set box.width_x=0.06"); absent = default.
using Origins = std::map<std::string, std::string, std::less<>>;

std::string location(std::string_view source_name, const toml::source_region& region) {
    std::string text(source_name);
    if (region.begin.line > 0) {
        text += ":" + std::to_string(region.begin.line) + ":" + std::to_string(region.begin.column);
    }
    return text;
}

// Stores node into the key's field; returns what is wrong when its type does not fit.
std::optional<std::string> assign(const KeyDescriptor& key, Config& config,
                                  const toml::node& node) {
    return std::visit(
        [&](const auto& access) -> std::optional<std::string> {
            using T = std::remove_cvref_t<decltype(access.read(config))>;
            if constexpr (std::is_same_v<T, std::int64_t>) {
                if (const auto* value = node.as_integer()) {
                    access.get(config) = value->get();
                    return std::nullopt;
                }
            } else if constexpr (std::is_same_v<T, double>) {
                if (const auto* value = node.as_floating_point()) {
                    access.get(config) = value->get();
                    return std::nullopt;
                }
                // `width_x = 1` means 1.0; TOML would otherwise make users write the ".0".
                if (const auto* value = node.as_integer()) {
                    access.get(config) = static_cast<double>(value->get());
                    return std::nullopt;
                }
            } else if constexpr (std::is_same_v<T, bool>) {
                if (const auto* value = node.as_boolean()) {
                    access.get(config) = value->get();
                    return std::nullopt;
                }
            } else if constexpr (std::is_same_v<T, std::string>) {
                if (const auto* value = node.as_string()) {
                    access.get(config) = value->get();
                    return std::nullopt;
                }
            }
            return std::string(key.key) + ": expected " + article(key.type_name()) + ", got " +
                   describe_node(node);
        },
        key.field);
}

// A problem found in a file, at its position there: toml++ iterates tables in key order, and
// people read messages best in the order of their file.
struct FileProblem {
    toml::source_position position;
    std::string message;
};

// The region of a key, or of its value where toml++ gave the key none.
const toml::source_region& region_of(const toml::key& key, const toml::node& node) {
    return key.source().begin.line > 0 ? key.source() : node.source();
}

void apply_table(const toml::table& root, std::string_view source_name, Config& config,
                 Origins& origins, std::vector<std::string>& all_problems) {
    std::vector<FileProblem> problems;
    const auto report = [&](const toml::source_region& region, const std::string& message) {
        problems.push_back({region.begin, location(source_name, region) + ": " + message});
    };
    for (auto&& [table_key, table_node] : root) {
        const std::string table_name(table_key.str());
        const bool known_table =
            std::any_of(table_list.begin(), table_list.end(),
                        [&](const TableDescriptor& t) { return t.name == table_name; });
        const auto* table = table_node.as_table();
        if (!table && known_table) {
            report(region_of(table_key, table_node), "'" + table_name + "' must be a table ([" +
                                                         table_name + "]), got " +
                                                         describe_node(table_node));
        } else if (!table) {
            report(region_of(table_key, table_node),
                   "unknown key '" + table_name + "'" + did_you_mean(suggest_key(table_name)));
        } else if (!known_table) {
            report(region_of(table_key, table_node),
                   "unknown table '" + table_name + "'" + did_you_mean(suggest_table(table_name)));
        } else {
            for (auto&& [name_key, node] : *table) {
                const std::string full = table_name + "." + std::string(name_key.str());
                const KeyDescriptor* key = find_config_key(full);
                if (!key) {
                    report(region_of(name_key, node),
                           std::string("unknown ") + (node.is_table() ? "table '" : "key '") +
                               full + "'" + did_you_mean(suggest_key(full)));
                } else if (auto problem = assign(*key, config, node)) {
                    report(node.source(), *problem);
                } else {
                    origins[full] = location(source_name, node.source());
                }
            }
        }
    }
    std::stable_sort(problems.begin(), problems.end(), [](const auto& a, const auto& b) {
        return a.position.line != b.position.line ? a.position.line < b.position.line
                                                  : a.position.column < b.position.column;
    });
    for (auto& problem : problems) all_problems.push_back(std::move(problem.message));
}

std::string_view trim(std::string_view text) {
    const auto begin = text.find_first_not_of(" \t");
    if (begin == std::string_view::npos) return {};
    const auto end = text.find_last_not_of(" \t");
    return text.substr(begin, end - begin + 1);
}

void apply_override(std::string_view assignment, Config& config, Origins& origins,
                    std::vector<std::string>& problems) {
    const std::string where = "--set " + std::string(assignment);
    const auto equals = assignment.find('=');
    if (equals == std::string_view::npos) {
        problems.push_back(where + ": expected key=value, e.g. --set particles.count=500");
        return;
    }
    const std::string_view name = trim(assignment.substr(0, equals));
    const std::string_view text = trim(assignment.substr(equals + 1));
    if (name.empty()) {
        problems.push_back(where + ": no key before '='; expected key=value");
        return;
    }
    const KeyDescriptor* key = find_config_key(name);
    if (!key) {
        problems.push_back(where + ": unknown key '" + std::string(name) + "'" +
                           did_you_mean(suggest_key(name)));
        return;
    }
    // A string key also takes a bare word (--set output.directory=runs/a), which TOML would not.
    const bool bare_string = std::holds_alternative<FieldAccess<std::string>>(key->field) &&
                             !text.starts_with('"') && !text.starts_with('\'');
    if (bare_string) {
        std::get<FieldAccess<std::string>>(key->field).get(config) = std::string(text);
        origins[std::string(name)] = where;
        return;
    }
    const std::string not_a_value = where + ": " + std::string(name) + ": expected " +
                                    article(key->type_name()) + ", got '" + std::string(text) + "'";
    toml::table parsed;
    try {
        const std::string document = "value = " + std::string(text);
        parsed = toml::parse(std::string_view(document), std::string_view("--set"));
    } catch (const toml::parse_error&) {
        problems.push_back(not_a_value);
        return;
    }
    const toml::node* node = parsed.get("value");
    if (parsed.size() != 1 || !node) {
        problems.push_back(not_a_value);
        return;
    }
    if (auto problem = assign(*key, config, *node)) {
        problems.push_back(where + ": " + *problem);
        return;
    }
    origins[std::string(name)] = where;
}

// ---------------------------------------------------------------------------------------------
// Validation

// "<where>: " before a message, or nothing for a default value.
std::string prefix(const Origins& origins, std::string_view key) {
    const auto found = origins.find(key);
    return found == origins.end() ? "" : found->second + ": ";
}

std::string value_text(const Origins& origins, std::string_view key, const Config& config,
                       std::string_view unit = "") {
    std::string text = message_value(*find_config_key(key), config);
    if (!unit.empty()) text += " " + std::string(unit);
    if (!origins.contains(key)) text += " (default)";
    return text;
}

std::vector<std::string> validate(const Config& config, const Origins& origins) {
    std::vector<std::string> problems;
    std::vector<std::string_view> out_of_range;
    for (const auto& key : key_table) {
        double value = 0.0;
        if (const auto* integer = std::get_if<FieldAccess<std::int64_t>>(&key.field)) {
            value = static_cast<double>(integer->read(config));
        } else if (const auto* real = std::get_if<FieldAccess<double>>(&key.field)) {
            value = real->read(config);
            if (!std::isfinite(value)) {
                problems.push_back(prefix(origins, key.key) + std::string(key.key) + " = " +
                                   value_text(origins, key.key, config) +
                                   " is not a finite number");
                out_of_range.push_back(key.key);
                continue;
            }
        } else if (const auto* text = std::get_if<FieldAccess<std::string>>(&key.field)) {
            const std::string& chosen = text->read(config);
            if (!key.choices.empty() &&
                std::find(key.choices.begin(), key.choices.end(), chosen) == key.choices.end()) {
                problems.push_back(prefix(origins, key.key) + std::string(key.key) + " = " +
                                   value_text(origins, key.key, config) +
                                   " is not allowed: must be " + choices_text(key.choices));
                out_of_range.push_back(key.key);
            }
            continue;
        } else {
            continue;
        }
        if (!key.range.contains(value)) {
            std::string message = prefix(origins, key.key) + std::string(key.key) + " = " +
                                  value_text(origins, key.key, config) +
                                  " is out of range: must be " + range_text(key.range);
            if (!key.reason.empty()) message += " (" + std::string(key.reason) + ")";
            problems.push_back(message);
            out_of_range.push_back(key.key);
        }
    }
    const auto valid = [&](std::initializer_list<std::string_view> keys) {
        return std::none_of(keys.begin(), keys.end(), [&](std::string_view k) {
            return std::find(out_of_range.begin(), out_of_range.end(), k) != out_of_range.end();
        });
    };
    if (!valid({"particles.aspect_ratio", "particles.equivalent_diameter"})) return problems;

    const Cylinder shape = particle_shape(config.particles);
    const double bounding_diameter = 2.0 * bounding_radius(shape);
    const std::string shape_text = "L/D = " + format_plain(config.particles.aspect_ratio) +
                                   ", d_p = " + format_plain(config.particles.equivalent_diameter) +
                                   " m";

    // A periodic box must hold two particles side by side, or one would touch its own image.
    for (const auto& [key, width] :
         {std::pair{std::string_view("box.width_x"), config.box.width_x},
          std::pair{std::string_view("box.width_y"), config.box.width_y}}) {
        if (valid({key}) && width < 2.0 * bounding_diameter) {
            problems.push_back(prefix(origins, key) + std::string(key) + " = " +
                               value_text(origins, key, config, "m") +
                               " is narrower than twice the particle's bounding diameter, 2 x " +
                               format_approx(bounding_diameter) +
                               " m = " + format_approx(2.0 * bounding_diameter) + " m (" +
                               shape_text + "): a particle would touch its own periodic image");
        }
    }

    // A tube must fit the box, and hold two particles side by side (N_t >= 2, the narrowest of
    // packed-bed tubes).
    if (config.container.shape == "tube" &&
        valid({"container.diameter", "box.width_x", "box.width_y"})) {
        const double diameter = config.container.tube_diameter(config.box);
        const double widest = std::min(config.box.width_x, config.box.width_y);
        if (!(diameter >= 2.0 * 2.0 * shape.radius) || diameter > widest) {
            problems.push_back(
                prefix(origins, "container.diameter") +
                "container.diameter = " + value_text(origins, "container.diameter", config, "m") +
                " must lie between twice the particle's diameter, 2 x " +
                format_approx(2.0 * shape.radius) + " m = " + format_approx(4.0 * shape.radius) +
                " m (" + shape_text + "), and the smaller box width " + format_approx(widest) +
                " m, for container.shape = \"tube\"");
        }
    }

    if (!valid({"box.height", "insertion.fill_bottom"})) return problems;
    const double fill_height = config.box.height - config.insertion.fill_bottom;
    if (fill_height < bounding_diameter) {
        problems.push_back(
            prefix(origins, "insertion.fill_bottom") +
            "insertion.fill_bottom = " + value_text(origins, "insertion.fill_bottom", config, "m") +
            " leaves " + format_approx(fill_height) +
            " m below box.height = " + value_text(origins, "box.height", config, "m") +
            ", less than the particle's bounding diameter " + format_approx(bounding_diameter) +
            " m (" + shape_text + ")");
        return problems;
    }

    if (!valid({"particles.count", "box.width_x", "box.width_y"})) return problems;
    // Random sequential insertion jams well below dense packing; refusing beyond half the fill
    // region only catches requests that cannot possibly work.
    const double particle_volume = static_cast<double>(config.particles.count) * volume(shape);
    const bool tube = config.container.shape == "tube";
    const double tube_diameter = config.container.tube_diameter(config.box);
    const double cross_section = tube ? 0.25 * std::numbers::pi * tube_diameter * tube_diameter
                                      : config.box.width_x * config.box.width_y;
    const double fill_volume = cross_section * fill_height;
    if (particle_volume > 0.5 * fill_volume) {
        const std::string region =
            tube ? "the tube of diameter " + format_approx(tube_diameter) + " m"
                 : format_approx(config.box.width_x) + " x " + format_approx(config.box.width_y);
        problems.push_back(prefix(origins, "particles.count") +
                           "particles.count = " + value_text(origins, "particles.count", config) +
                           " does not fit: their volume " + format_approx(particle_volume) +
                           " m^3 is more than half of the fill region " + region + " x " +
                           format_approx(fill_height) + " m = " + format_approx(fill_volume) +
                           " m^3; lower the count or enlarge the " + (tube ? "tube" : "box"));
    }
    return problems;
}

std::vector<std::string> check(Config& config, std::string_view toml_text,
                               std::string_view source_name, bool has_file,
                               const std::vector<std::string>& overrides) {
    std::vector<std::string> problems;
    Origins origins;
    if (has_file) {
        try {
            const toml::table root = toml::parse(toml_text, source_name);
            apply_table(root, source_name, config, origins, problems);
        } catch (const toml::parse_error& error) {
            problems.push_back(location(source_name, error.source()) +
                               ": TOML syntax error: " + std::string(error.description()));
        }
    }
    for (const auto& assignment : overrides) apply_override(assignment, config, origins, problems);
    const auto range_problems = validate(config, origins);
    problems.insert(problems.end(), range_problems.begin(), range_problems.end());
    return problems;
}

std::string join_problems(const std::vector<std::string>& problems) {
    std::string text = "invalid configuration (" + std::to_string(problems.size()) +
                       (problems.size() == 1 ? " problem):" : " problems):");
    for (const auto& problem : problems) text += "\n  " + problem;
    return text;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public interface

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error(join_problems(problems)), problems_(std::move(problems)) {}

bool NumericRange::contains(double value) const {
    const bool above = min_open ? value > min : value >= min;
    const bool below = max_open ? value < max : value <= max;
    return above && below;
}

std::string NumericRange::describe() const {
    const bool has_min = std::isfinite(min);
    const bool has_max = std::isfinite(max);
    if (has_min && has_max) {
        return std::string(min_open ? "(" : "[") + format_plain(min) + ", " + format_plain(max) +
               (max_open ? ")" : "]");
    }
    if (has_min) return std::string(min_open ? "> " : ">= ") + format_plain(min);
    if (has_max) return std::string(max_open ? "< " : "<= ") + format_plain(max);
    return "any";
}

std::string_view KeyDescriptor::type_name() const {
    return std::visit(
        [](const auto& access) -> std::string_view {
            using T = std::remove_cvref_t<decltype(access.read(std::declval<const Config&>()))>;
            if constexpr (std::is_same_v<T, std::int64_t>) return "integer";
            if constexpr (std::is_same_v<T, double>) return "floating-point number";
            if constexpr (std::is_same_v<T, bool>) return "boolean";
            return "string";
        },
        field);
}

std::span<const KeyDescriptor> config_keys() {
    return key_table;
}

std::vector<KeyDifference> differing_keys(const Config& a, const Config& b) {
    std::vector<KeyDifference> out;
    for (const KeyDescriptor& key : config_keys()) {
        std::visit(
            [&](const auto& field) {
                const auto& value_a = field.read(a);
                const auto& value_b = field.read(b);
                if (value_a == value_b) return;
                const auto text = [](const auto& value) {
                    std::ostringstream line;
                    line.precision(17);
                    line << value;
                    return line.str();
                };
                out.push_back({key.key, text(value_a), text(value_b)});
            },
            key.field);
    }
    return out;
}

const KeyDescriptor* find_config_key(std::string_view key) {
    const auto found = std::find_if(key_table.begin(), key_table.end(),
                                    [key](const KeyDescriptor& d) { return d.key == key; });
    return found == key_table.end() ? nullptr : &*found;
}

Config parse_config(std::string_view toml_text, std::string_view source_name,
                    const std::vector<std::string>& overrides) {
    Config config;
    auto problems = check(config, toml_text, source_name, true, overrides);
    if (!problems.empty()) throw ConfigError(std::move(problems));
    return config;
}

Config load_config(const std::optional<std::filesystem::path>& file,
                   const std::vector<std::string>& overrides) {
    Config config;
    std::string text;
    if (file) {
        // An ifstream opens a directory and reads it as empty: the defaults, silently.
        std::error_code error;
        if (std::filesystem::is_directory(*file, error))
            throw ConfigError({file->string() + ": is a directory, not a config file"});
        std::ifstream stream(*file, std::ios::binary);
        if (!stream) {
            throw ConfigError({file->string() + ": cannot read the config file" +
                               (std::filesystem::exists(*file) ? "" : " (no such file)")});
        }
        std::ostringstream buffer;
        buffer << stream.rdbuf();
        text = buffer.str();
    }
    auto problems = check(config, text, file ? file->string() : "", file.has_value(), overrides);
    if (!problems.empty()) throw ConfigError(std::move(problems));
    return config;
}

std::vector<std::string> validate_config(const Config& config) {
    return validate(config, {});
}

std::string to_toml(const Config& config) {
    std::string out =
        "# cylpack run configuration, SI units throughout. Unlisted keys take their defaults:\n"
        "# the paper's Table 2 at L/D = 1 (`cylpack config` prints them all).\n";
    for (const auto& table : table_list) {
        out += "\n# " + std::string(table.meaning) + "\n[" + std::string(table.name) + "]\n";
        for (const auto& key : key_table) {
            if (key.table() != table.name) continue;
            out += "# " + std::string(key.meaning);
            const std::string bounds = range_text(key.range);
            if (std::holds_alternative<FieldAccess<bool>>(key.field)) {
                out += "; true or false";
            } else if (std::holds_alternative<FieldAccess<std::int64_t>>(key.field)) {
                out += "; integer, " + bounds;
            } else if (std::holds_alternative<FieldAccess<double>>(key.field)) {
                out += "; " +
                       (key.unit == "-" ? std::string("dimensionless") : std::string(key.unit)) +
                       ", " + bounds;
            } else if (!key.choices.empty()) {
                out += "; " + choices_text(key.choices);
            }
            out += "\n" + std::string(key.name()) + " = " + toml_value(key, config) + "\n";
        }
    }
    return out;
}

namespace {

// Prose for a Markdown table cell: a backslash, '|' and '*' would otherwise end the cell or start
// emphasis, and '<' before a letter would open an HTML tag ("<CN>", "runs/<timestamp>").
std::string markdown_text(std::string_view text) {
    std::string out;
    for (std::size_t k = 0; k < text.size(); ++k) {
        const char ch = text[k];
        const char next = k + 1 < text.size() ? text[k + 1] : ' ';
        if (ch == '\\' || ch == '|' || ch == '*') {
            out += '\\';
            out += ch;
        } else if (ch == '<' && (std::isalpha(static_cast<unsigned char>(next)) || next == '/' ||
                                 next == '!' || next == '?')) {
            out += "&lt;";
        } else {
            out += ch;
        }
    }
    return out;
}

// "integer, `> 0`", "`[0.05, 20]`: the shapes cylpack accepts", "`true` or `false`", "text",
// "`\"binary\"` or `\"ascii\"`".
std::string markdown_allowed(const KeyDescriptor& key) {
    std::string text;
    if (std::holds_alternative<FieldAccess<bool>>(key.field)) return "`true` or `false`";
    if (std::holds_alternative<FieldAccess<std::string>>(key.field)) {
        if (key.choices.empty()) return "text";
        for (std::size_t k = 0; k < key.choices.size(); ++k) {
            if (k > 0) text += k + 1 == key.choices.size() ? " or " : ", ";
            text += "`" + toml_string(key.choices[k]) + "`";
        }
        return text;
    }
    if (std::holds_alternative<FieldAccess<std::int64_t>>(key.field)) text = "integer, ";
    text += "`" + key.range.describe() + "`";
    if (!key.reason.empty()) text += ": " + markdown_text(key.reason);
    return text;
}

}  // namespace

std::string config_reference_markdown() {
    const Config defaults;
    std::string out =
        "# Configuration reference\n"
        "\n"
        "<!-- Generated from the key table in src/io/config.cpp by `cylpack config --markdown`;\n"
        "     edit the table, not this file, and regenerate it from the repository root with\n"
        "     `./build/cylpack config --markdown --output docs/config.md`. -->\n"
        "\n"
        "Every key of a cylpack run configuration, by table. A case file is TOML in SI units; a "
        "key it leaves out takes the default below (the paper's Table 2 at L/D = 1 where the "
        "paper gives one). `--set table.key=value` overrides one key after the file, the value "
        "written as in TOML (a string key also takes a bare word). `cylpack config` prints "
        "every key as commented TOML with its default, `cylpack config case.toml` a case file "
        "resolved and validated. An unknown table or key is an error that names it and the "
        "nearest known one, and so is a value of the wrong type or outside its allowed range "
        "(`[a, b]` includes both ends, `(a, b)` neither).\n"
        "\n"
        "Besides each key's own range, a configuration must fit its box: `box.width_x` and "
        "`box.width_y` at least twice the particle's bounding diameter (else a particle would "
        "touch its own periodic image), `box.height` - `insertion.fill_bottom` at least one "
        "bounding diameter, and the particles' volume at most half of the fill region "
        "`box.width_x` × `box.width_y` × (`box.height` - `insertion.fill_bottom`).\n"
        "\n"
        "Tables:";
    for (std::size_t t = 0; t < table_list.size(); ++t) {
        const std::string name(table_list[t].name);
        out += (t == 0 ? " " : ", ") + ("[" + name + "](#" + name + ")");
    }
    out += ".\n";
    for (const auto& table : table_list) {
        out += "\n## " + std::string(table.name) + "\n\n" + markdown_text(table.meaning) + "\n\n";
        out += "| key | unit | default | allowed | meaning |\n|---|---|---|---|---|\n";
        for (const auto& key : key_table) {
            if (key.table() != table.name) continue;
            const std::string unit = key.unit == "-" ? "–" : markdown_text(key.unit);
            out += "| `" + std::string(key.key) + "` | " + unit + " | `" +
                   toml_value(key, defaults) + "` | " + markdown_allowed(key) + " | " +
                   markdown_text(key.meaning) + " |\n";
        }
    }
    return out;
}

void add_set_option(CLI::App& command, std::vector<std::string>& overrides) {
    command
        .add_option(
            "--set", overrides,
            "Override one config key, e.g. --set particles.count=500 (repeatable; the value "
            "is a TOML scalar)")
        ->type_name("KEY=VALUE")
        // One value per --set, so that a positional argument after it is not swallowed.
        ->allow_extra_args(false);
}

}  // namespace cylpack
