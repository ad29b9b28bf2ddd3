#include "io/measured_scalars.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "body/json_read.hpp"

namespace fallrecon::measured {
namespace {

struct Quantity {
    const char* name;
    bool per_segment;
    const char* unit;                       // SI
    std::vector<std::pair<std::string, double>> units;  // accepted -> factor to SI
};

const std::vector<Quantity>& quantities() {
    static const std::vector<Quantity> list = {
        {"head_peak_force_N", false, "N", {{"N", 1.0}, {"kN", 1e3}}},
        {"hic15", false, "1", {{"1", 1.0}, {"", 1.0}}},
        {"peak_force_N", true, "N", {{"N", 1.0}, {"kN", 1e3}}},
        {"first_contact_time_s", true, "s", {{"s", 1.0}, {"ms", 1e-3}}},
        {"impact_velocity_m_s", true, "m/s", {{"m/s", 1.0}}},
        {"peak_force_rise_time_s", true, "s", {{"s", 1.0}, {"ms", 1e-3}}},
    };
    return list;
}

const Quantity* find_quantity(const std::string& name) {
    for (const Quantity& q : quantities())
        if (name == q.name) return &q;
    return nullptr;
}

std::string known_list() {
    std::string list;
    for (const Quantity& q : quantities())
        list += (list.empty() ? "" : ", ") + std::string(q.name) + (q.per_segment ? ":<segment>" : "");
    return list;
}

}  // namespace

bool is_known_scalar(const std::string& quantity) { return find_quantity(quantity) != nullptr; }
bool scalar_needs_segment(const std::string& quantity) {
    const Quantity* q = find_quantity(quantity);
    return q && q->per_segment;
}

std::vector<MeasuredChannel> read_scalars_json(const nlohmann::json& document, const std::string& file) {
    using json_read::JsonField;
    const JsonField root(document, file);
    JsonField list = root;
    if (document.is_object()) {
        root.reject_unknown_keys({"observations", "description", "source"});
        list = root.member("observations", "a list of {name, value, sigma, unit}");
    }
    const std::size_t n = list.array_size("a list of observations {name, value, sigma, unit}");
    std::vector<MeasuredChannel> channels;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < n; ++i) {
        const JsonField item = list.element(i);
        item.require_object("an observation {name, value, sigma, unit}");
        item.reject_unknown_keys({"name", "value", "sigma", "unit", "source"});
        const JsonField name_field = item.member("name", "the observed quantity's name");
        const std::string name = name_field.string();
        const auto colon = name.find(':');
        const std::string quantity = name.substr(0, colon);
        const std::string qualifier = colon == std::string::npos ? "" : name.substr(colon + 1);
        const Quantity* q = find_quantity(quantity);
        if (!q) name_field.fail("expected one of " + known_list() + ", got '" + name + "'");
        if (q->per_segment && qualifier.empty()) name_field.fail("expected '" + quantity + ":<segment>' (which segment), got '" + name + "'");
        if (!q->per_segment && colon != std::string::npos)
            name_field.fail("expected '" + quantity + "' without a ':' qualifier, got '" + name + "'");
        if (!seen.insert(name).second) name_field.fail("expected each observation once, got '" + name + "' again");
        double factor = 1.0;
        if (const auto unit = item.optional_member("unit")) {
            const std::string u = unit->string();
            bool ok = false;
            std::string accepted;
            for (const auto& [text, f] : q->units) {
                accepted += (accepted.empty() ? "" : ", ") + ("'" + text + "'");
                if (u == text) {
                    ok = true;
                    factor = f;
                }
            }
            if (!ok) unit->fail("expected a unit for " + quantity + " (" + accepted + "), got '" + u + "'");
        }
        const JsonField value = item.member("value", "the observed value");
        const double v = value.number("a finite number");
        const JsonField sigma = item.member("sigma", "its uncertainty (one standard deviation, same unit), > 0");
        const double s = sigma.number("a number > 0");
        if (!(s > 0.0)) sigma.fail_got("an uncertainty > 0");
        MeasuredChannel c;
        c.name = name;
        c.kind = ChannelKind::scalar;
        c.subject = quantity;
        c.component = qualifier;
        c.unit = q->unit;
        c.samples.push_back({std::numeric_limits<double>::quiet_NaN(), v * factor});
        c.sigma = s * factor;
        c.sigma_source = SigmaSource::given;
        c.file = file;
        c.json_pointer = item.pointer();
        channels.push_back(std::move(c));
    }
    return channels;
}

std::vector<MeasuredChannel> read_scalars_file(const std::string& path) {
    return read_scalars_json(json_read::parse_json_file(path), path);
}

nlohmann::json scalars_to_json(const std::vector<MeasuredChannel>& scalars) {
    nlohmann::json list = nlohmann::json::array();
    for (const MeasuredChannel& c : scalars) {
        if (c.kind != ChannelKind::scalar || c.samples.size() != 1) continue;
        list.push_back({{"name", c.name}, {"value", c.samples[0].value}, {"sigma", c.sigma}, {"unit", c.unit}});
    }
    return {{"observations", list}};
}

}  // namespace fallrecon::measured
