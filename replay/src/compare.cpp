#include "zimp/replay/compare.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string_view>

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

const FieldRule* rule_for(const std::vector<FieldRule>& rules, const std::string& channel, const std::string& column,
                          const std::string& bare) {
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

void decode_into(const Output& o, std::vector<FieldValue>& fields) {
  const auto type = channel_type(o.channel);
  zimp_schemas().decode_values(type->name, o.bytes.data(), o.bytes.size(), fields);
}

// A side's value is null where that side lacks the field; both point into a DiffScratch.
struct FieldDiff {
  const FieldValue* recorded = nullptr;
  const FieldValue* replayed = nullptr;
  std::string bare;  // the column without indices: "grf" for "grf[3][2]"
  double abs = 0.0, rel = 0.0;
  const std::string& column() const { return recorded != nullptr ? recorded->column : replayed->column; }
};

std::string text_of(const FieldValue* v) { return v != nullptr ? v->to_text() : "absent"; }

// Kept from one message to the next: a plan has a thousand fields, and allocating them anew for
// every message was most of the time a differing replay took.
struct DiffScratch {
  std::vector<FieldValue> recorded, replayed;
  std::vector<FieldDiff> diffs;
};

// The fields of a and b that differ beyond their rule, in field order (a field only one side
// has, from a variable-length array, is "absent" on the other), into s.diffs. Values are compared
// as numbers, bit for bit unless a rule says otherwise.
void diff_fields(const Output& a, const Output& b, const std::vector<FieldRule>& rules, DiffScratch& s) {
  decode_into(a, s.recorded);
  decode_into(b, s.replayed);
  s.diffs.clear();
  auto consider = [&](const FieldValue* x, const FieldValue* y) {
    if (x != nullptr && y != nullptr && x->same_value(*y)) return;
    FieldDiff d{x, y, without_indices(x != nullptr ? x->column : y->column)};
    const FieldRule* r = rule_for(rules, a.channel, d.column(), d.bare);
    if (r != nullptr && r->ignore) return;
    if (x != nullptr && y != nullptr && x->form != FieldValue::Form::kText && y->form != FieldValue::Form::kText) {
      const double vx = *x->number(), vy = *y->number();
      d.abs = std::fabs(vx - vy);
      const double scale = std::max(std::fabs(vx), std::fabs(vy));
      d.rel = scale > 0 ? d.abs / scale : 0.0;
      if (r != nullptr && d.abs <= std::max(r->abs, r->rel * scale)) return;
    }
    s.diffs.push_back(std::move(d));
  };
  const std::vector<FieldValue>&fa = s.recorded, &fb = s.replayed;
  // Same array lengths (nearly always): the same columns in the same order.
  bool aligned = fa.size() == fb.size();
  for (std::size_t i = 0; aligned && i < fa.size(); ++i) aligned = fa[i].column == fb[i].column;
  if (aligned) {
    for (std::size_t i = 0; i < fa.size(); ++i) consider(&fa[i], &fb[i]);
    return;
  }
  std::map<std::string_view, const FieldValue*> only_b;
  for (const FieldValue& v : fb) only_b[v.column] = &v;
  for (const FieldValue& v : fa) {
    const auto it = only_b.find(v.column);
    const FieldValue* other = it == only_b.end() ? nullptr : it->second;
    if (it != only_b.end()) only_b.erase(it);
    consider(&v, other);
  }
  for (const FieldValue& v : fb) {  // in b's field order
    if (only_b.count(v.column) != 0) consider(nullptr, &v);
  }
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
  std::vector<FieldValue> fields;
  for (const Output& o : outputs) {
    if (o.channel != channel || o.utime < from || o.utime >= to) continue;
    decode_into(o, fields);
    for (const FieldValue& v : fields) {
      if (v.column != column) continue;
      if (const auto x = v.number()) out.emplace_back(o.utime, *x);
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
  std::map<std::string, long> counted_at;       // the last message (index in recorded) a field was counted in
  std::map<std::string, DiffScratch> scratch;  // per channel: each keeps its own message shape
  Comparison c;
  auto note = [&](const Output& rec, const std::string& field, const std::string& a, const std::string& b) {
    if (!c.first) c.first = Divergence{rec.utime, rec.seq, rec.channel, field, a, b};
  };
  for (std::size_t message = 0; message < recorded.size(); ++message) {
    const Output& rec = recorded[message];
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
    DiffScratch& channel_scratch = scratch[rec.channel];
    diff_fields(rec, rep, rules, channel_scratch);
    const std::vector<FieldDiff>& diffs = channel_scratch.diffs;
    if (diffs.empty()) continue;
    ++c.differences;
    if (!c.first) note(rec, diffs.front().column(), text_of(diffs.front().recorded), text_of(diffs.front().replayed));
    FieldSummary* f = nullptr;  // the elements of an array come one after the other: one lookup for all
    const std::string* bare = nullptr;
    for (const FieldDiff& d : diffs) {
      if (f == nullptr || d.bare != *bare) {
        const std::string name = rec.channel + "." + d.bare;
        f = &fields[name];
        bare = &d.bare;
        if (f->field.empty()) {
          f->field = name;
          f->first_column = d.column();
        }
        long& at = counted_at.try_emplace(name, -1).first->second;
        if (at != static_cast<long>(message)) ++f->messages;
        at = static_cast<long>(message);
      }
      f->max_abs = std::max(f->max_abs, d.abs);
      f->max_rel = std::max(f->max_rel, d.rel);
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
