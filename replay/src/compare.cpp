#include "zimp/replay/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>

#include "wire.hpp"
#include "zimp/common/error.hpp"
#include "zimp/lcm_schema.hpp"

namespace zimp::replay {
namespace {

std::string without_indices(const std::string& column) {
  std::string s;
  int depth = 0;
  for (char c : column) {
    if (c == '[') ++depth;
    if (depth == 0) s += c;
    if (c == ']') --depth;
  }
  return s;
}

const FieldRule* rule_for(const std::vector<FieldRule>& rules, const std::string& channel, const std::string& column) {
  const std::string bare = without_indices(column);
  const FieldRule* found = nullptr;
  for (const FieldRule& r : rules) {  // the last rule that matches wins: --tolerance after a default
    if (r.pattern == column || r.pattern == bare || r.pattern == channel + "." + column || r.pattern == channel + "." + bare) {
      found = &r;
    }
  }
  return found;
}

std::optional<double> number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (end == nullptr || *end != '\0') return std::nullopt;
  return v;
}

using Columns = std::vector<std::pair<std::string, std::string>>;

Columns columns_of(const Output& o) {
  const auto type = channel_type(o.channel);
  return zimp_schemas().decode(type->name, o.bytes.data(), o.bytes.size());
}

struct FieldDiff {
  std::string column, recorded, replayed;
  double abs = 0.0, rel = 0.0;
};

// The fields of a and b that differ beyond their rule, in field order (a field only one side
// has, from a variable-length array, is "absent" on the other).
std::vector<FieldDiff> diff_fields(const Output& a, const Output& b, const std::vector<FieldRule>& rules) {
  const Columns ca = columns_of(a), cb = columns_of(b);
  std::map<std::string, const std::string*> vb;
  for (const auto& [k, v] : cb) vb[k] = &v;
  std::vector<FieldDiff> out;
  auto consider = [&](const std::string& col, const std::string& ra, const std::string& rb) {
    if (ra == rb) return;
    const FieldRule* r = rule_for(rules, a.channel, col);
    if (r != nullptr && r->ignore) return;
    FieldDiff d{col, ra, rb};
    const auto x = number(ra), y = number(rb);
    if (x && y) {
      d.abs = std::fabs(*x - *y);
      const double scale = std::max(std::fabs(*x), std::fabs(*y));
      d.rel = scale > 0 ? d.abs / scale : 0.0;
      if (r != nullptr && d.abs <= std::max(r->abs, r->rel * scale)) return;
    }
    out.push_back(std::move(d));
  };
  for (const auto& [k, v] : ca) {
    const auto it = vb.find(k);
    consider(k, v, it == vb.end() ? "absent" : *it->second);
    if (it != vb.end()) vb.erase(it);
  }
  for (const auto& [k, v] : cb) {
    if (vb.count(k) != 0) consider(k, "absent", v);
  }
  return out;
}

}  // namespace

FieldRule parse_tolerance(const std::string& text) {
  const auto eq = text.find('=');
  FieldRule r;
  if (eq == std::string::npos || eq == 0) throw InputError("--tolerance '" + text + "': expected FIELD=ABS[,REL]");
  r.pattern = text.substr(0, eq);
  const std::string values = text.substr(eq + 1);
  const auto comma = values.find(',');
  const auto a = number(values.substr(0, comma));
  const auto b = comma == std::string::npos ? std::optional<double>(0.0) : number(values.substr(comma + 1));
  if (!a || !b || !std::isfinite(*a) || !std::isfinite(*b) || *a < 0 || *b < 0) {
    throw InputError("--tolerance '" + text + "': ABS and REL must be finite numbers >= 0");
  }
  r.abs = *a;
  r.rel = *b;
  return r;
}

std::vector<std::pair<std::int64_t, double>> field_over_time(const std::vector<Output>& outputs, const std::string& channel,
                                                             const std::string& column, std::int64_t from, std::int64_t to) {
  std::vector<std::pair<std::int64_t, double>> out;
  for (const Output& o : outputs) {
    if (o.channel != channel || o.utime < from || o.utime >= to) continue;
    for (const auto& [k, v] : columns_of(o)) {
      if (k != column) continue;
      if (const auto x = number(v)) out.emplace_back(o.utime, *x);
      break;
    }
  }
  return out;
}

Comparison compare_outputs(const std::vector<Output>& recorded, const std::vector<Output>& replayed,
                           const std::vector<FieldRule>& rules) {
  std::map<std::string, std::vector<const Output*>> by_channel;
  for (const Output& o : replayed) by_channel[o.channel].push_back(&o);
  std::map<std::string, std::size_t> next;
  std::map<std::string, FieldSummary> fields;
  Comparison c;
  auto note = [&](const Output& rec, const std::string& field, const std::string& a, const std::string& b) {
    if (!c.first) c.first = Divergence{rec.utime, rec.seq, rec.channel, field, a, b};
  };
  for (const Output& rec : recorded) {
    ++c.compared;
    const auto& list = by_channel[rec.channel];
    std::size_t& i = next[rec.channel];
    if (i >= list.size()) {
      ++c.differences;
      note(rec, "(message)", "present", "absent");
      FieldSummary& f = fields[rec.channel + ".(message)"];
      f.field = rec.channel + ".(message)";
      ++f.messages;
      continue;
    }
    const Output& rep = *list[i++];
    if (rec.bytes == rep.bytes) continue;
    const std::vector<FieldDiff> diffs = diff_fields(rec, rep, rules);
    if (diffs.empty()) continue;
    ++c.differences;
    note(rec, diffs.front().column, diffs.front().recorded, diffs.front().replayed);
    std::map<std::string, bool> counted;
    for (const FieldDiff& d : diffs) {
      const std::string name = rec.channel + "." + without_indices(d.column);
      FieldSummary& f = fields[name];
      f.field = name;
      if (f.first_column.empty()) f.first_column = d.column;
      if (!counted[name]) ++f.messages;
      counted[name] = true;
      f.max_abs = std::max(f.max_abs, d.abs);
      f.max_rel = std::max(f.max_rel, d.rel);
    }
  }
  for (const auto& [ch, list] : by_channel) {  // replayed messages the recording does not have
    for (std::size_t i = next[ch]; i < list.size(); ++i) {
      ++c.compared;
      ++c.differences;
      if (!c.first) c.first = Divergence{list[i]->utime, list[i]->seq, ch, "(message)", "absent", "present"};
      FieldSummary& f = fields[ch + ".(message)"];
      f.field = ch + ".(message)";
      ++f.messages;
    }
  }
  for (auto& [k, f] : fields) c.fields.push_back(f);
  return c;
}

}  // namespace zimp::replay
