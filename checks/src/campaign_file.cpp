#include "zimp/checks/campaign_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <optional>

#include "zimp/checks/thresholds.hpp"
#include "zimp/common/error.hpp"
#include "zimp/common/files.hpp"
#include "zimp/core/config.hpp"

namespace zimp::checks {
namespace {

namespace fs = std::filesystem;

std::string flow(const YAML::Node& n) {
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

bool looks_like_path(const std::string& v) {
  return v.find('/') != std::string::npos || v.ends_with(".yaml") || v.ends_with(".yml");
}

// Strings that name an existing file relative to `dir` become absolute, so that the expanded
// scenario can live in the run's folder (its `robot: ../aliengo.yaml` still resolves).
void absolutise_paths(YAML::Node n, const fs::path& dir) {
  if (n.IsScalar()) {
    const std::string v = n.Scalar();
    if (!looks_like_path(v)) return;
    std::error_code ec;
    const fs::path p = dir / v;
    if (fs::path(v).is_relative() && fs::is_regular_file(p, ec)) n = fs::weakly_canonical(p).string();
    return;
  }
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) absolutise_paths(it->second, dir);
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) absolutise_paths(n[i], dir);
  }
}

std::vector<std::string> split_dotted(const std::string& dotted) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t dot; (dot = dotted.find('.', start)) != std::string::npos; start = dot + 1) parts.push_back(dotted.substr(start, dot - start));
  parts.push_back(dotted.substr(start));
  return parts;
}

// A set: or axis key must name a key of the base scenario: a campaign varies what its base says,
// so a misspelt key is an error here, not a new key the session would ignore (or reject).
void check_names_base(const YAML::Node& base, const std::string& dotted, const std::string& base_path,
                      const ConfigReader& at, const std::string& field) {
  YAML::Node node = base;
  std::string so_far;
  for (const std::string& part : split_dotted(dotted)) {
    std::vector<std::string> here;
    if (node.IsMap()) {
      for (const auto& kv : node) here.push_back(kv.first.as<std::string>());
    }
    if (std::find(here.begin(), here.end(), part) == here.end()) {
      const std::string near = nearest_name(part, here);
      at.fail(field, "'" + dotted + "' names nothing in the base scenario " + base_path +
                         (near.empty() ? "" : ", did you mean " + so_far + near + "?"));
    }
    so_far += part + ".";
    node.reset(node[part]);
  }
}

// Sets `dotted.key` (a key of the base scenario: check_names_base) in `root` to `value`.
void set_path(YAML::Node root, const std::string& dotted, const YAML::Node& value) {
  const std::vector<std::string> parts = split_dotted(dotted);
  YAML::Node node = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) node.reset(node[parts[i]]);
  node[parts.back()] = YAML::Clone(value);
}

std::string sanitise(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-') ? c : '-';
  return out;
}

}  // namespace

CampaignFile parse_campaign(const std::string& yaml_text, const std::string& source, const std::string& base_dir) {
  const ConfigReader root(yaml_text, source);
  const ConfigReader c = root.child("campaign");
  CampaignFile f;
  f.path = source;
  f.name = c.text("name");
  const YAML::Node doc = YAML::Load(yaml_text)["campaign"];
  const YAML::Node ax = doc["axes"];
  const std::vector<ConfigReader> axis_readers = c.has("axes") && ax.IsSequence() ? c.child("axes").items() : std::vector<ConfigReader>{};
  // The bases: the one base_scenario, or each value of a base_scenario axis.
  struct Base {
    std::string path, text;
    YAML::Node doc;
  };
  std::vector<Base> bases;
  const auto read_base = [](const ConfigReader& at, const std::string& field, const std::string& path) {
    Base b{path, "", {}};
    try {
      b.text = read_text_file(path);
    } catch (const InputError& e) {
      at.fail(field, e.what());
    }
    try {
      b.doc = YAML::Load(b.text);
    } catch (const YAML::Exception& e) {
      at.fail(field, path + ": malformed YAML at line " + std::to_string(e.mark.line + 1));
    }
    return b;
  };
  std::optional<std::size_t> base_axis;
  for (std::size_t i = 0; i < axis_readers.size(); ++i) {
    if (!ax[i].IsMap() || !ax[i]["key"] || ax[i]["key"].as<std::string>() != kBaseScenarioAxisKey) continue;
    const std::string field = "axes[" + std::to_string(i) + "]";
    if (base_axis) c.fail(field + ".key", "a second base_scenario axis (one is allowed)");
    base_axis = i;
    const YAML::Node values = ax[i]["values"];
    if (!values.IsSequence() || values.size() == 0) c.fail(field, "needs name, key and a non-empty list of values");
    for (std::size_t k = 0; k < values.size(); ++k) {
      const std::string path = fs::weakly_canonical(fs::path(base_dir) / values[k].as<std::string>()).string();
      bases.push_back(read_base(axis_readers[i], "values[" + std::to_string(k) + "]", path));
    }
  }
  if (base_axis && c.has("base_scenario")) c.fail("base_scenario", "given beside a base_scenario axis: one or the other");
  if (!base_axis) bases.push_back(read_base(c, "base_scenario", fs::weakly_canonical(fs::path(base_dir) / c.text("base_scenario")).string()));
  if (axis_readers.empty() || ax.size() == 0) c.fail("axes", "needs a non-empty list of axes");
  f.base_scenario = bases.front().path;
  f.base_text = bases.front().text;
  const auto check_names_bases = [&](const std::string& dotted, const ConfigReader& at, const std::string& field) {
    for (const Base& b : bases) check_names_base(b.doc, dotted, b.path, at, field);
  };
  if (c.has("set")) {
    if (!doc["set"].IsMap()) c.fail("set", "must be a mapping of dotted keys to values");
    const ConfigReader set = c.child("set");
    for (auto it = doc["set"].begin(); it != doc["set"].end(); ++it) {
      const std::string key = it->first.as<std::string>();
      set.allow(key);
      check_names_bases(key, set, key);
      YAML::Node v = YAML::Clone(it->second);
      absolutise_paths(v, base_dir);
      f.set.push_back({key, flow(v)});
    }
  }
  for (std::size_t i = 0; i < ax.size(); ++i) {
    const std::string field = "axes[" + std::to_string(i) + "]";
    const YAML::Node a = ax[i];
    const ConfigReader& ar = axis_readers[i];
    if (!a.IsMap() || !ar.has("name") || !ar.has("key") || !ar.has("values") || !a["values"].IsSequence() || a["values"].size() == 0) {
      c.fail(field, "needs name, key and a non-empty list of values");
    }
    CampaignAxis axis;
    axis.name = ar.text("name");
    axis.key = ar.text("key");
    if (base_axis == i) {
      for (const Base& b : bases) {
        axis.values.push_back(b.path);
        axis.labels.push_back(fs::path(b.path).stem().string());
        axis.base_texts.push_back(b.text);
      }
    } else {
      check_names_bases(axis.key, ar, "key");
      for (std::size_t k = 0; k < a["values"].size(); ++k) {
        YAML::Node v = YAML::Clone(a["values"][k]);
        absolutise_paths(v, base_dir);
        axis.values.push_back(flow(v));
        axis.labels.push_back(v.IsScalar() && looks_like_path(v.Scalar()) ? fs::path(v.Scalar()).stem().string() : flow(v));
      }
    }
    for (const auto& existing : f.axes) {
      if (existing.name == axis.name) c.fail(field + ".name", "'" + axis.name + "' is used twice");
    }
    if (ar.has("labels")) {
      if (!a["labels"].IsSequence() || a["labels"].size() != axis.values.size()) {
        c.fail(field + ".labels", "needs one label per value (" + std::to_string(axis.values.size()) + ")");
      }
      for (std::size_t k = 0; k < axis.values.size(); ++k) axis.labels[k] = a["labels"][k].as<std::string>();
    }
    for (std::size_t k = 0; k < axis.labels.size(); ++k) {
      if (std::count(axis.labels.begin(), axis.labels.end(), axis.labels[k]) > 1) {
        c.fail(field + ".labels", "label '" + axis.labels[k] + "' names two values (give labels:)");
      }
    }
    f.axes.push_back(axis);
  }
  auto axis_named = [&f](const std::string& n) {
    return std::any_of(f.axes.begin(), f.axes.end(), [&n](const CampaignAxis& a) { return a.name == n; });
  };
  if (c.has("group_by")) {
    for (std::size_t i = 0; i < doc["group_by"].size(); ++i) {
      const std::string n = doc["group_by"][i].as<std::string>();
      if (!axis_named(n)) c.fail("group_by[" + std::to_string(i) + "]", "no axis named '" + n + "'");
      f.group_by.push_back(n);
    }
  } else {
    for (const CampaignAxis& a : f.axes) {
      if (a.name != "seed") f.group_by.push_back(a.name);
    }
  }
  if (c.has("violin")) {
    const ConfigReader v = c.child("violin");
    f.violin_x = v.text("x");
    if (!axis_named(f.violin_x)) v.fail("x", "no axis named '" + f.violin_x + "'");
    if (v.has("panels")) {
      for (std::size_t i = 0; i < doc["violin"]["panels"].size(); ++i) {
        const std::string n = doc["violin"]["panels"][i].as<std::string>();
        if (!axis_named(n)) v.fail("panels[" + std::to_string(i) + "]", "no axis named '" + n + "'");
        f.violin_panels.push_back(n);
      }
      if (f.violin_panels.size() > 2) v.fail("panels", "at most two axes (rows, columns)");
    }
    if (v.has("y_range")) {
      const std::vector<double> r = v.numbers("y_range");
      if (r.size() != 2 || !(r[0] < r[1])) v.fail("y_range", "expected [min, max] with min < max (m)");
      f.violin_y_min = r[0];
      f.violin_y_max = r[1];
    }
  }
  f.session_command = c.text_or("session_command", "{zimp} session --scenario {scenario} --out {out} --json");
  root.reject_unknown_keys();
  return f;
}

CampaignFile load_campaign(const std::string& path) {
  return parse_campaign(read_text_file(path), path, fs::path(path).parent_path().string());
}

std::vector<CampaignRun> expand_campaign(const CampaignFile& f) {
  // Each base (the one, or each value of the base_scenario axis), its paths absolute, `set:` applied.
  const auto base_axis = std::find_if(f.axes.begin(), f.axes.end(), [](const CampaignAxis& a) { return a.key == kBaseScenarioAxisKey; });
  std::vector<YAML::Node> bases;
  const auto load_base = [&f](const std::string& path, const std::string& text) {
    YAML::Node base;
    try {
      base = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw ConfigError(path, "(document)", std::string("malformed YAML: ") + e.what());
    }
    absolutise_paths(base, fs::path(path).parent_path());
    for (const auto& [key, value] : f.set) set_path(base, key, YAML::Load(value));
    return base;
  };
  if (base_axis == f.axes.end()) {
    bases.push_back(load_base(f.base_scenario, f.base_text));
  } else {
    for (std::size_t k = 0; k < base_axis->values.size(); ++k) bases.push_back(load_base(base_axis->values[k], base_axis->base_texts[k]));
  }
  const auto base_axis_index = static_cast<std::size_t>(base_axis - f.axes.begin());

  std::vector<CampaignRun> runs;
  std::vector<std::size_t> index(f.axes.size(), 0);
  while (true) {
    YAML::Node doc = YAML::Clone(bases[base_axis == f.axes.end() ? 0 : index[base_axis_index]]);
    CampaignRun run;
    for (std::size_t a = 0; a < f.axes.size(); ++a) {
      const CampaignAxis& axis = f.axes[a];
      if (axis.key != kBaseScenarioAxisKey) set_path(doc, axis.key, YAML::Load(axis.values[index[a]]));
      run.labels.push_back(axis.labels[index[a]]);
      if (a) run.id.push_back('_');
      run.id.append(sanitise(axis.name)).append("-").append(sanitise(axis.labels[index[a]]));
    }
    YAML::Emitter e;
    e << doc;
    run.scenario_yaml = std::string(e.c_str()) + "\n";
    parse_thresholds(run.scenario_yaml, f.path + " (run " + run.id + ")");  // a bad `checks:` before any session runs
    runs.push_back(std::move(run));
    // Odometer over the axes, last axis fastest.
    std::size_t a = f.axes.size();
    while (a > 0 && ++index[a - 1] == f.axes[a - 1].values.size()) index[--a] = 0;
    if (a == 0) break;
  }
  return runs;
}

}  // namespace zimp::checks
