// Planning of `cylpack sweep`: sweep-file parsing, case list, seeds, names and the core split.
#include "sweep/sweep_plan.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <set>
#include <sstream>
#include <variant>

#include "engine/simulation.hpp"
#include "io/simulation_config.hpp"

namespace cylpack::sweep {
namespace {

std::string join_problems(const std::vector<std::string>& problems) {
    std::string text = "invalid sweep (" + std::to_string(problems.size()) +
                       (problems.size() == 1 ? " problem):" : " problems):");
    for (const auto& problem : problems) text += "\n  " + problem;
    return text;
}

std::string shortest(double value) {
    std::array<char, 64> buffer{};
    const auto result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
    return std::string(buffer.data(), result.ptr);
}

std::string location(std::string_view source, const toml::source_region& region) {
    std::string text(source);
    if (region.begin.line > 0) {
        // Appended piecewise: "..." + std::string&& trips GCC 12's false -Wrestrict (PR 105329).
        text += ':';
        text += std::to_string(region.begin.line);
        text += ':';
        text += std::to_string(region.begin.column);
    }
    return text;
}

const toml::source_region& region_of(const toml::key& key, const toml::node& node) {
    return key.source().begin.line > 0 ? key.source() : node.source();
}

std::string describe(const toml::node& node) {
    switch (node.type()) {
        case toml::node_type::string:
            return "a string";
        case toml::node_type::integer:
            return "an integer";
        case toml::node_type::floating_point:
            return "a floating-point number";
        case toml::node_type::boolean:
            return "a boolean";
        case toml::node_type::array:
            return "an array";
        case toml::node_type::table:
            return "a table";
        default:
            return "a date or time";
    }
}

constexpr std::array<std::string_view, 8> sweep_keys{"base", "aspect_ratios", "replicas", "seed",
                                                     "jobs", "threads",       "out",      "report"};

std::size_t edit_distance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> previous(b.size() + 1), current(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) previous[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        current[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j)
            current[j] = std::min({previous[j] + 1, current[j - 1] + 1,
                                   previous[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
        std::swap(previous, current);
    }
    return previous[b.size()];
}

std::string suggestion(std::string_view unknown) {
    std::string_view best;
    std::size_t best_score = std::clamp<std::size_t>(unknown.size() / 3, 1, 3) + 1;
    for (std::string_view key : sweep_keys) {
        const std::size_t score = edit_distance(unknown, key);
        if (score < best_score) {
            best_score = score;
            best = key;
        }
    }
    return best.empty() ? "" : "; did you mean 'sweep." + std::string(best) + "'?";
}

// The TOML scalar as `--set` reads it back (load_config parses the right-hand side as TOML).
std::optional<std::string> scalar_text(const toml::node& node) {
    if (const auto* v = node.as_integer()) return std::to_string(v->get());
    if (const auto* v = node.as_floating_point()) {
        std::string text = shortest(v->get());
        if (text.find_first_of(".eEni") == std::string::npos) text += ".0";
        return text;
    }
    if (const auto* v = node.as_boolean()) return v->get() ? "true" : "false";
    if (const auto* v = node.as_string()) {
        std::string quoted = "\"";
        for (char c : v->get()) {
            if (c == '"' || c == '\\') quoted += '\\';
            quoted += c;
        }
        return quoted + "\"";
    }
    return std::nullopt;
}

// [set] holds config keys nested as TOML writes them (`particles.count = 2000` is a dotted key);
// each leaf becomes one "table.name=value" override.
void collect_overrides(const toml::table& table, const std::string& prefix, std::string_view source,
                       SweepFile& file, std::vector<std::string>& problems) {
    for (auto&& [key, node] : table) {
        const std::string name =
            prefix.empty() ? std::string(key.str()) : prefix + "." + std::string(key.str());
        if (const auto* sub = node.as_table()) {
            collect_overrides(*sub, name, source, file, problems);
        } else if (auto text = scalar_text(node)) {
            file.overrides.push_back({name + "=" + *text, location(source, node.source())});
        } else {
            problems.push_back(location(source, region_of(key, node)) + ": set." + name +
                               ": expected a number, boolean or string, got " + describe(node));
        }
    }
}

template <class T>
std::optional<Given<T>> take(const toml::node& node, const std::string& where, std::string_view key,
                             std::vector<std::string>& problems);

template <>
std::optional<Given<std::int64_t>> take(const toml::node& node, const std::string& where,
                                        std::string_view key, std::vector<std::string>& problems) {
    if (const auto* v = node.as_integer()) return Given<std::int64_t>{v->get(), where};
    problems.push_back(where + ": sweep." + std::string(key) + ": expected an integer, got " +
                       describe(node));
    return std::nullopt;
}

template <>
std::optional<Given<std::string>> take(const toml::node& node, const std::string& where,
                                       std::string_view key, std::vector<std::string>& problems) {
    if (const auto* v = node.as_string()) return Given<std::string>{v->get(), where};
    problems.push_back(where + ": sweep." + std::string(key) + ": expected a string, got " +
                       describe(node));
    return std::nullopt;
}

template <>
std::optional<Given<bool>> take(const toml::node& node, const std::string& where,
                                std::string_view key, std::vector<std::string>& problems) {
    if (const auto* v = node.as_boolean()) return Given<bool>{v->get(), where};
    problems.push_back(where + ": sweep." + std::string(key) + ": expected a boolean, got " +
                       describe(node));
    return std::nullopt;
}

void check_at_least(const std::optional<Given<std::int64_t>>& value, std::string_view key,
                    std::int64_t minimum, std::vector<std::string>& problems) {
    if (value && value->value < minimum)
        problems.push_back(value->origin + ": sweep." + std::string(key) + " = " +
                           std::to_string(value->value) +
                           ": must be >= " + std::to_string(minimum));
}

void apply_sweep_table(const toml::table& table, std::string_view source,
                       const std::filesystem::path& folder, SweepFile& file,
                       std::vector<std::string>& problems) {
    for (auto&& [key, node] : table) {
        const std::string name(key.str());
        const std::string where = location(source, region_of(key, node));
        if (name == "base") {
            if (auto v = take<std::string>(node, where, name, problems)) {
                std::filesystem::path path(v->value);
                if (path.is_relative()) path = folder / path;
                file.base = Given<std::filesystem::path>{path, where};
            }
        } else if (name == "aspect_ratios") {
            const auto* array = node.as_array();
            if (!array) {
                problems.push_back(where +
                                   ": sweep.aspect_ratios: expected an array of numbers, "
                                   "got " +
                                   describe(node));
                continue;
            }
            Given<std::vector<double>> list{{}, where};
            std::set<double> seen;
            for (const toml::node& item : *array) {
                const std::string item_where = location(source, item.source());
                std::optional<double> value;
                if (const auto* f = item.as_floating_point()) value = f->get();
                if (const auto* i = item.as_integer()) value = static_cast<double>(i->get());
                if (!value) {
                    problems.push_back(item_where +
                                       ": sweep.aspect_ratios: expected a number, got " +
                                       describe(item));
                } else if (!std::isfinite(*value) || *value <= 0.0) {
                    problems.push_back(item_where + ": sweep.aspect_ratios: " + shortest(*value) +
                                       ": an aspect ratio must be a positive number");
                } else if (!seen.insert(*value).second) {
                    problems.push_back(item_where + ": sweep.aspect_ratios: " + shortest(*value) +
                                       " is listed twice");
                } else {
                    list.value.push_back(*value);
                }
            }
            if (array->empty())
                problems.push_back(where + ": sweep.aspect_ratios: the list is empty");
            file.aspect_ratios = list;
        } else if (name == "replicas") {
            file.replicas = take<std::int64_t>(node, where, name, problems);
        } else if (name == "seed") {
            file.seed = take<std::int64_t>(node, where, name, problems);
        } else if (name == "jobs") {
            file.jobs = take<std::int64_t>(node, where, name, problems);
        } else if (name == "threads") {
            file.threads = take<std::int64_t>(node, where, name, problems);
        } else if (name == "out") {
            file.out = take<std::string>(node, where, name, problems);
        } else if (name == "report") {
            file.report = take<bool>(node, where, name, problems);
        } else {
            problems.push_back(where + ": unknown key 'sweep." + name + "'" + suggestion(name));
        }
    }
    check_at_least(file.replicas, "replicas", 1, problems);
    check_at_least(file.seed, "seed", 0, problems);
    check_at_least(file.jobs, "jobs", 1, problems);
    check_at_least(file.threads, "threads", 1, problems);
}

// (line, column) of a "source:line:column: ..." text; (0, 0) when it has none.
std::pair<long, long> position_in(const std::string& text, std::string_view source) {
    if (!text.starts_with(source) || text.size() <= source.size() || text[source.size()] != ':')
        return {0, 0};
    char* end = nullptr;
    const long line = std::strtol(text.c_str() + source.size() + 1, &end, 10);
    const long column = *end == ':' ? std::strtol(end + 1, nullptr, 10) : 0;
    return {line, column};
}

// toml++ walks a table in key order; people read messages, and expect overrides applied, in the
// order of their file.
template <class T, class Text>
void sort_by_position(std::vector<T>& items, std::string_view source, Text text) {
    std::stable_sort(items.begin(), items.end(), [&](const T& a, const T& b) {
        return position_in(text(a), source) < position_in(text(b), source);
    });
}

std::uint64_t splitmix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

// Keys the sweep sets per case, and what to use instead.
struct ReservedKey {
    std::string_view key;
    std::string_view instead;
};
constexpr std::array reserved_keys{
    ReservedKey{"particles.aspect_ratio", "--aspect-ratios or sweep.aspect_ratios"},
    ReservedKey{"run.seed", "--seed or sweep.seed (replica seeds derive from it)"},
    ReservedKey{"run.threads", "--threads or sweep.threads"},
    ReservedKey{"output.directory", "--out or sweep.out (cases go to DIR/ar<L/D>[_r<k>])"},
};

// Keys that limit or pace a run, or say what it writes, but do not change the packing it makes.
bool pacing_key(std::string_view key) {
    return key == "run.max_time" || key == "run.max_steps" || key == "run.threads" ||
           key == "run.checkpoint_interval" || key.starts_with("output.");
}

}  // namespace

SweepError::SweepError(std::vector<std::string> problems)
    : std::runtime_error(join_problems(problems)), problems_(std::move(problems)) {}

SweepFile parse_sweep_file(std::string_view text, std::string_view source_name,
                           const std::filesystem::path& folder) {
    SweepFile file;
    std::vector<std::string> problems;
    try {
        const toml::table root = toml::parse(text, source_name);
        for (auto&& [key, node] : root) {
            const std::string name(key.str());
            const std::string where = location(source_name, region_of(key, node));
            const auto* table = node.as_table();
            if (name == "sweep" && table) {
                apply_sweep_table(*table, source_name, folder, file, problems);
            } else if (name == "set" && table) {
                collect_overrides(*table, "", source_name, file, problems);
            } else if (name == "sweep" || name == "set") {
                problems.push_back(where + ": '" + name + "' must be a table ([" + name +
                                   "]), got " + describe(node));
            } else {
                problems.push_back(where + ": unknown " + (table ? "table '" : "key '") + name +
                                   "'; a sweep file has [sweep] and [set] (config keys for "
                                   "every case) only");
            }
        }
    } catch (const toml::parse_error& error) {
        problems.push_back(location(source_name, error.source()) +
                           ": TOML syntax error: " + std::string(error.description()));
    }
    sort_by_position(problems, source_name, [](const std::string& p) { return p; });
    sort_by_position(file.overrides, source_name,
                     [](const Given<std::string>& o) { return o.origin; });
    if (!problems.empty()) throw SweepError(std::move(problems));
    return file;
}

SweepFile load_sweep_file(const std::filesystem::path& path) {
    // An ifstream opens a directory and reads it as empty: the default sweep, silently.
    std::error_code error;
    if (std::filesystem::is_directory(path, error))
        throw SweepError({path.string() + ": is a directory, not a sweep file"});
    std::ifstream stream(path, std::ios::binary);
    if (!stream)
        throw SweepError({path.string() + ": cannot read the sweep file" +
                          (std::filesystem::exists(path) ? "" : " (no such file)")});
    std::ostringstream buffer;
    buffer << stream.rdbuf();
    return parse_sweep_file(buffer.str(), path.string(), path.parent_path());
}

std::vector<double> parse_aspect_ratio_list(std::string_view text, std::string_view origin) {
    std::vector<double> values;
    std::vector<std::string> problems;
    std::set<double> seen;
    std::size_t start = 0;
    while (start <= text.size()) {
        const std::size_t comma = std::min(text.find(',', start), text.size());
        std::string_view item = text.substr(start, comma - start);
        while (!item.empty() && (item.front() == ' ' || item.front() == '\t'))
            item.remove_prefix(1);
        while (!item.empty() && (item.back() == ' ' || item.back() == '\t')) item.remove_suffix(1);
        const std::string where = std::string(origin) + " '" + std::string(text) + "'";
        double value = 0.0;
        const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
        if (item.empty()) {
            problems.push_back(where +
                               ": an empty item; expected numbers separated by commas, "
                               "e.g. 0.5,1,2");
        } else if (error != std::errc() || end != item.data() + item.size()) {
            problems.push_back(where + ": '" + std::string(item) + "' is not a number");
        } else if (!std::isfinite(value) || value <= 0.0) {
            problems.push_back(where + ": " + std::string(item) +
                               ": an aspect ratio must be a positive number");
        } else if (!seen.insert(value).second) {
            problems.push_back(where + ": " + std::string(item) + " is listed twice");
        } else {
            values.push_back(value);
        }
        start = comma + 1;
    }
    if (!problems.empty()) throw SweepError(std::move(problems));
    return values;
}

std::int64_t replica_seed(std::int64_t base_seed, int replica) {
    if (replica == 0) return base_seed;
    const std::uint64_t mixed = splitmix64(static_cast<std::uint64_t>(base_seed) ^
                                           splitmix64(static_cast<std::uint64_t>(replica)));
    return static_cast<std::int64_t>(mixed >> 33);
}

std::string format_aspect_ratio(double aspect_ratio) {
    std::string text = shortest(aspect_ratio);
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
}

std::string case_name(double aspect_ratio, int replica) {
    std::string name = "ar" + format_aspect_ratio(aspect_ratio);
    if (replica > 0) name += "_r" + std::to_string(replica);
    return name;
}

ParallelSplit split_cores(int cores, int cases_to_run, std::optional<int> jobs,
                          std::optional<int> threads) {
    cores = std::max(cores, 1);
    const int cases = std::max(cases_to_run, 1);
    ParallelSplit split;
    if (jobs && threads) {
        split.jobs = *jobs;
        split.threads = *threads;
        split.oversubscribed = static_cast<long long>(*jobs) * *threads > cores;
    } else if (jobs) {
        split.jobs = *jobs;
        split.threads = std::max(1, cores / *jobs);
    } else if (threads) {
        split.threads = *threads;
        split.jobs = std::clamp(cores / *threads, 1, cases);
    } else {
        split.jobs = std::min(cores, cases);
        split.threads = std::max(1, cores / split.jobs);
    }
    return split;
}

SweepPlan plan_sweep(const SweepSettings& settings) {
    std::vector<std::string> problems;
    for (const auto& o : settings.overrides) {
        const std::string key = o.value.substr(0, o.value.find('='));
        for (const ReservedKey& r : reserved_keys)
            if (key == r.key)
                problems.push_back(o.origin + ": " + std::string(r.key) +
                                   " is set by the sweep for each case; use " +
                                   std::string(r.instead));
    }
    if (settings.replicas < 1)
        problems.push_back("--replicas " + std::to_string(settings.replicas) + ": must be >= 1");
    if (settings.aspect_ratios.empty())
        problems.push_back(settings.aspect_ratios_origin + ": no aspect ratios to run");
    if (!problems.empty()) throw SweepError(std::move(problems));

    std::vector<std::string> overrides;
    for (const auto& o : settings.overrides) overrides.push_back(o.value);
    // "--set <assignment>" in a ConfigError means the override; name where it was given instead.
    const auto origin_of = [&](std::string problem) {
        for (const auto& o : settings.overrides) {
            const std::string tag = "--set " + o.value;
            if (problem.starts_with(tag) && o.origin != tag)
                return o.origin + " (set " + o.value + ")" + problem.substr(tag.size());
        }
        return problem;
    };

    SweepPlan plan;
    plan.base = settings.base;
    plan.replicas = settings.replicas;
    try {
        plan.base_seed = settings.base_seed ? *settings.base_seed
                                            : load_config(settings.base, overrides).run.seed;
    } catch (const ConfigError& error) {
        for (const auto& p : error.problems()) problems.push_back(origin_of(p));
        throw SweepError(std::move(problems));
    }

    for (double aspect_ratio : settings.aspect_ratios) {
        for (int replica = settings.first_replica; replica < settings.replicas; ++replica) {
            SweepCase c;
            c.aspect_ratio = aspect_ratio;
            c.replica = replica;
            c.seed = replica_seed(plan.base_seed, replica);
            c.name = case_name(aspect_ratio, replica);
            c.overrides = overrides;
            c.overrides.push_back("particles.aspect_ratio=" + shortest(aspect_ratio));
            c.overrides.push_back("run.seed=" + std::to_string(c.seed));
            try {
                c.config = load_config(settings.base, c.overrides);
                c.time_step = choose_time_step(c.config).time_step;
                c.cost = static_cast<double>(c.config.particles.count) / c.time_step;
            } catch (const ConfigError& error) {
                for (const auto& p : error.problems()) {
                    std::string message = origin_of(p);
                    const std::string ar_tag =
                        "--set particles.aspect_ratio=" + shortest(aspect_ratio);
                    if (message.starts_with(ar_tag))
                        message = settings.aspect_ratios_origin + ": L/D " +
                                  format_aspect_ratio(aspect_ratio) + message.substr(ar_tag.size());
                    else
                        message = "case " + c.name + ": " + message;
                    if (std::find(problems.begin(), problems.end(), message) == problems.end())
                        problems.push_back(message);
                }
                continue;
            } catch (const SetupError& error) {
                problems.push_back("case " + c.name + ": " + error.what());
                continue;
            }
            plan.cases.push_back(std::move(c));
        }
    }
    if (!problems.empty()) throw SweepError(std::move(problems));
    return plan;
}

SweepCase plan_replica(SweepSettings settings, double aspect_ratio, int replica) {
    settings.aspect_ratios = {aspect_ratio};
    settings.first_replica = replica;
    settings.replicas = replica + 1;
    return plan_sweep(settings).cases.front();
}

std::vector<std::string> physics_differences(const Config& a, const Config& b) {
    std::vector<std::string> out;
    for (const KeyDifference& d : differing_keys(a, b))
        if (!pacing_key(d.key))
            out.push_back(std::string(d.key) + ": " + d.value_a + " vs " + d.value_b);
    return out;
}

}  // namespace cylpack::sweep
