// Case directory inspection for resume, and aggregation of finished cases into sweep tables.
#include "sweep/sweep_results.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "io/checkpoint.hpp"
#include "io/csv.hpp"
#include "sweep/sweep_plan.hpp"

namespace cylpack::sweep {
namespace {

using Json = nlohmann::ordered_json;

std::optional<Json> read_json(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    Json json = Json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (json.is_discarded() || !json.is_object()) return std::nullopt;
    return json;
}

// A summary.json that pour wrote to the end (settle_reason and the step count are there).
bool complete_summary(const Json& j) {
    return j.contains("settle_reason") && j["settle_reason"].is_string() && j.contains("steps");
}

// analysis.json is written last by `cylpack analyze` (after every curve file), so a parsing one
// with its packing block means a complete analysis.
bool complete_analysis(const Json& j) {
    return j.contains("packing") && j["packing"].is_object() &&
           j["packing"].contains("packing_density");
}

std::string label_of(const Json& element, std::size_t index) {
    if (element.contains("delta_cr_over_R") && element["delta_cr_over_R"].is_number())
        return "delta_cr_" + io::format_number(element["delta_cr_over_R"].get<double>()) + "R";
    return std::to_string(index);
}

void flatten(const Json& json, const std::string& prefix,
             std::vector<std::pair<std::string, double>>& out) {
    for (auto it = json.begin(); it != json.end(); ++it) {
        const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
        const Json& value = it.value();
        if (name == "units" || name == "run.directory") continue;
        if (it.key() == "delta_cr_over_R" && prefix.find(".delta_cr_") != std::string::npos)
            continue;  // already in the element's name
        if (value.is_boolean()) {
            out.emplace_back(name, value.get<bool>() ? 1.0 : 0.0);
        } else if (value.is_number()) {
            out.emplace_back(name, value.get<double>());
        } else if (value.is_object()) {
            flatten(value, name, out);
        } else if (value.is_array()) {
            for (std::size_t k = 0; k < value.size(); ++k)
                if (value[k].is_object())
                    flatten(value[k], name + "." + label_of(value[k], k), out);
        }
    }
}

std::string number_or_empty(double value) {
    return std::isfinite(value) ? io::format_number(value) : "";
}

std::string record(const std::vector<std::string>& fields) {
    std::ostringstream out;
    io::write_csv_record(out, fields);
    return out.str();
}

// Quantity names in first-seen order over the cases.
std::vector<std::string> quantity_order(const std::vector<CaseScalars>& cases) {
    std::vector<std::string> order;
    std::map<std::string, bool> seen;
    for (const auto& c : cases)
        for (const auto& [key, value] : c.values)
            if (seen.emplace(key, true).second) order.push_back(key);
    return order;
}

std::optional<double> value_of(const CaseScalars& c, const std::string& key) {
    for (const auto& [k, v] : c.values)
        if (k == key) return v;
    return std::nullopt;
}

}  // namespace

const char* case_state_name(CaseState state) {
    switch (state) {
        case CaseState::fresh:
            return "fresh";
        case CaseState::resume:
            return "resume";
        case CaseState::analyze:
            return "analyze";
        case CaseState::done:
            return "done";
        case CaseState::failed:
            return "failed";
    }
    return "fresh";
}

CaseInspection inspect_case(const std::filesystem::path& directory, const Config& planned) {
    CaseInspection result;
    const auto config_path = directory / "config.toml";
    if (std::filesystem::exists(config_path)) {
        try {
            result.config_differences = physics_differences(load_config(config_path), planned);
            for (auto& d : result.config_differences) {
                const auto at = d.find(" vs ");
                d = d.substr(0, at) + " there, " + d.substr(at + 4) + " in the sweep";
            }
        } catch (const ConfigError& error) {
            result.config_differences.push_back(std::string("config.toml does not load: ") +
                                                error.what());
        }
    }
    const auto summary = read_json(directory / "summary.json");
    if (summary && complete_summary(*summary)) {
        result.settle_reason = (*summary)["settle_reason"].get<std::string>();
        const auto& wall = (*summary)["wall_time"];
        const auto& threads = (*summary)["threads"];
        if (wall.is_number() && threads.is_number_integer() &&
            summary->value("wall_time_covers_every_session", false))
            result.core_seconds = wall.get<double>() * threads.get<double>();
        if (result.settle_reason == "error") {
            result.state = CaseState::failed;
            result.detail = summary->value("error", std::string("the run stopped on an error"));
            return result;
        }
        const auto analysis = read_json(directory / "analysis.json");
        result.state =
            analysis && complete_analysis(*analysis) ? CaseState::done : CaseState::analyze;
        return result;
    }
    result.state = std::filesystem::exists(directory / io::checkpoint_file_name) ? CaseState::resume
                                                                                 : CaseState::fresh;
    return result;
}

double estimate_seconds_left(const std::vector<EtaCase>& cases, int jobs, int threads) {
    double cost_left = 0.0;
    for (const auto& c : cases)
        if (c.left) cost_left += c.cost;
    if (cost_left == 0.0) return 0.0;
    const auto rate = [&](auto counts, auto seconds) {
        double s = 0.0, cost = 0.0;
        for (const auto& c : cases)
            if (counts(c)) {
                s += seconds(c);
                cost += c.cost;
            }
        return cost > 0.0 ? s / cost : 0.0;
    };
    const auto wall = [](const EtaCase& c) { return c.wall_seconds; };
    double per_cost = rate([](const EtaCase& c) { return c.finished_here && c.fresh_here; }, wall);
    if (per_cost == 0.0) per_cost = rate([](const EtaCase& c) { return c.finished_here; }, wall);
    if (per_cost == 0.0)
        per_cost = rate([](const EtaCase& c) { return !c.finished_here && c.core_seconds > 0.0; },
                        [&](const EtaCase& c) { return c.core_seconds / std::max(1, threads); });
    if (per_cost == 0.0) return std::numeric_limits<double>::quiet_NaN();
    return per_cost * cost_left / std::max(1, jobs);
}

std::vector<std::pair<std::string, double>> flatten_scalars(const nlohmann::ordered_json& json,
                                                            const std::string& prefix) {
    std::vector<std::pair<std::string, double>> out;
    flatten(json, prefix, out);
    return out;
}

std::vector<int> replicas_beyond_plan(const std::filesystem::path& sweep_directory,
                                      double aspect_ratio, int planned_replicas) {
    const std::string prefix = case_name(aspect_ratio, 0) + "_r";
    std::vector<int> found;
    std::error_code error;
    for (const auto& entry : std::filesystem::directory_iterator(sweep_directory, error)) {
        const std::string name = entry.path().filename().string();
        if (!name.starts_with(prefix) || !entry.is_directory(error)) continue;
        const std::string digits = name.substr(prefix.size());
        if (digits.empty() || digits.size() > 6 ||
            !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
            continue;
        const int replica = std::stoi(digits);
        // "ar1.0_r01" is no case's name: only the spelling case_name gives counts.
        if (replica >= planned_replicas && case_name(aspect_ratio, replica) == name)
            found.push_back(replica);
    }
    std::sort(found.begin(), found.end());
    return found;
}

CaseScalars read_case_scalars(const std::filesystem::path& directory, double aspect_ratio,
                              int replica, std::int64_t seed) {
    CaseScalars c;
    c.name = directory.filename().string();
    c.aspect_ratio = aspect_ratio;
    c.replica = replica;
    c.seed = seed;
    if (const auto analysis = read_json(directory / "analysis.json"))
        c.values = flatten_scalars(*analysis);
    if (const auto summary = read_json(directory / "summary.json")) {
        c.settle_reason = summary->value("settle_reason", std::string());
        c.source_revision = summary->value("source_revision", std::string());
        Json numbers = Json::object();
        for (auto it = summary->begin(); it != summary->end(); ++it)
            if (it.value().is_number()) numbers[it.key()] = it.value();
        for (auto& entry : flatten_scalars(numbers, "pour")) c.values.push_back(std::move(entry));
        c.values.emplace_back("pour.settled", c.settle_reason == "settled" ? 1.0 : 0.0);
    }
    return c;
}

CaseScalars failed_case_scalars(const std::filesystem::path& directory, double aspect_ratio,
                                int replica, std::int64_t seed, std::string failure) {
    CaseScalars c;
    c.name = directory.filename().string();
    c.aspect_ratio = aspect_ratio;
    c.replica = replica;
    c.seed = seed;
    c.state = case_state_name(CaseState::failed);
    c.failure = std::move(failure);
    if (const auto summary = read_json(directory / "summary.json")) {
        c.settle_reason = summary->value("settle_reason", std::string());
        c.source_revision = summary->value("source_revision", std::string());
    }
    return c;
}

Spread spread(const std::vector<double>& values) {
    Spread s;
    double sum = 0.0;
    for (double v : values)
        if (std::isfinite(v)) {
            ++s.n;
            sum += v;
        }
    if (s.n == 0) {
        s.mean = s.standard_deviation = std::numeric_limits<double>::quiet_NaN();
        return s;
    }
    s.mean = sum / s.n;
    double squares = 0.0;
    for (double v : values)
        if (std::isfinite(v)) squares += (v - s.mean) * (v - s.mean);
    s.standard_deviation =
        s.n > 1 ? std::sqrt(squares / (s.n - 1)) : std::numeric_limits<double>::quiet_NaN();
    return s;
}

std::string sweep_csv(const std::vector<CaseScalars>& cases) {
    const std::vector<std::string> keys = quantity_order(cases);
    std::vector<double> ratios;
    for (const auto& c : cases) ratios.push_back(c.aspect_ratio);
    std::sort(ratios.begin(), ratios.end());
    ratios.erase(std::unique(ratios.begin(), ratios.end()), ratios.end());

    std::vector<std::string> header{"aspect_ratio", "cases", "settled", "failed"};
    for (const auto& key : keys) {
        header.push_back(key + ".mean");
        header.push_back(key + ".std");
        header.push_back(key + ".n");
    }
    std::string text = record(header);
    for (double ratio : ratios) {
        int count = 0, settled = 0, failed = 0;
        for (const auto& c : cases)
            if (c.aspect_ratio == ratio && c.state != "done") {
                ++failed;
            } else if (c.aspect_ratio == ratio) {
                ++count;
                settled += c.settle_reason == "settled" ? 1 : 0;
            }
        std::vector<std::string> row{io::format_number(ratio), std::to_string(count),
                                     std::to_string(settled), std::to_string(failed)};
        for (const auto& key : keys) {
            std::vector<double> values;
            for (const auto& c : cases)
                if (c.aspect_ratio == ratio && c.state == "done")
                    if (auto v = value_of(c, key)) values.push_back(*v);
            const Spread s = spread(values);
            row.push_back(number_or_empty(s.mean));
            row.push_back(number_or_empty(s.standard_deviation));
            row.push_back(std::to_string(s.n));
        }
        text += record(row);
    }
    return text;
}

std::string sweep_cases_csv(const std::vector<CaseScalars>& cases) {
    const std::vector<std::string> keys = quantity_order(cases);
    std::vector<std::string> header{"name",          "aspect_ratio",    "replica", "seed",
                                    "settle_reason", "source_revision", "state",   "failure"};
    header.insert(header.end(), keys.begin(), keys.end());
    std::string text = record(header);
    std::vector<const CaseScalars*> sorted;
    for (const auto& c : cases) sorted.push_back(&c);
    std::stable_sort(sorted.begin(), sorted.end(), [](const auto* a, const auto* b) {
        return a->aspect_ratio != b->aspect_ratio ? a->aspect_ratio < b->aspect_ratio
                                                  : a->replica < b->replica;
    });
    for (const CaseScalars* c : sorted) {
        std::vector<std::string> row{c->name,
                                     io::format_number(c->aspect_ratio),
                                     std::to_string(c->replica),
                                     std::to_string(c->seed),
                                     c->settle_reason,
                                     c->source_revision,
                                     c->state,
                                     c->failure};
        for (const auto& key : keys) {
            const auto v = value_of(*c, key);
            row.push_back(v ? number_or_empty(*v) : "");
        }
        text += record(row);
    }
    return text;
}

}  // namespace cylpack::sweep
