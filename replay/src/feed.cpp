#include "zimp/replay/feed.hpp"

#include <algorithm>
#include <optional>
#include <vector>

#include "wire.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/error.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/log_writer.hpp"

namespace zimp::replay {
namespace {

// An input message as outputs name it: the node's input channel (its index in NodeIo::inputs),
// seq and utime.
struct Key {
  int channel = -1;
  std::int64_t seq = 0, utime = 0;
  auto operator<=>(const Key&) const = default;
};

int input_index(const NodeIo& io, std::string_view channel) {
  for (std::size_t i = 0; i < io.inputs.size(); ++i) {
    if (io.inputs[i].channel == channel) return static_cast<int>(i);
  }
  return -1;
}

// Every input message of the log, by what names it: its bytes in one arena. Sorted once read
// (a realtime log need not hold a channel's messages in seq order); of two with the same name,
// the later one in the log.
class InputIndex {
 public:
  InputIndex() { arena_.reserve(std::size_t{64} << 20); }  // an hour-long log grows it; a minute's fits
  void add(const Key& k, const std::uint8_t* data, std::size_t size) {
    entries_.push_back({k, entries_.size(), arena_.size(), size});
    arena_.insert(arena_.end(), data, data + size);
  }
  void sort() {
    std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
      return a.key != b.key ? a.key < b.key : a.order < b.order;
    });
  }
  // The bytes of the message named k, or nullopt when the log does not hold it.
  std::optional<std::pair<const std::uint8_t*, std::size_t>> find(const Key& k) const {
    auto it = std::upper_bound(entries_.begin(), entries_.end(), k, [](const Key& key, const Entry& e) { return key < e.key; });
    if (it == entries_.begin() || (--it)->key != k) return std::nullopt;
    return std::pair{arena_.data() + it->offset, it->size};
  }

 private:
  struct Entry {
    Key key;
    std::size_t order, offset, size;
  };
  std::vector<Entry> entries_;
  std::vector<std::uint8_t> arena_;
};

std::string hex(std::int64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(v));
  return buf;
}

// The event's type hash against this build's, for a channel the node reads or writes.
void check_hash(const std::string& log, const recorder::LogEvent& ev) {
  const std::string ch(ev.channel);
  const auto type = channel_type(ch);
  if (!type) return;
  const auto h = wire_hash(ev.data, ev.size);
  if (h && *h != type->hash) {
    throw InputError(log + ": " + ch + " carries type hash " + hex(*h) + ", not zimp." + type->name + "'s " +
                     hex(type->hash) + " (a log of another schema version)");
  }
}

// The output (its bytes only `with_bytes`), and when `inputs` is given what it names.
std::optional<Output> output_of(const NodeIo& io, std::string_view channel, const std::uint8_t* data, std::size_t size,
                                bool with_bytes = true, std::vector<input_ref_t>* inputs = nullptr) {
  auto h = decode_header(channel, data, size);
  if (!h) return std::nullopt;
  if (channel == channel::kEvent && h->source != io.event_source) return std::nullopt;  // another node's
  Output o;
  o.channel = std::string(channel);
  if (with_bytes) o.bytes.assign(data, data + size);
  o.utime = h->utime;
  o.seq = h->seq;
  for (const input_ref_t& r : h->inputs) {
    if (r.channel == io.tick) {
      o.tick_seq = r.seq;
      o.tick_utime = r.utime;
      break;
    }
  }
  if (inputs != nullptr) *inputs = std::move(h->inputs);
  return o;
}

// The output channels whose messages carry a machine measurement (fed as data, RECORDED/CHANNEL).
std::vector<std::string> measured_channels(const NodeIo& io) {
  std::vector<std::string> out;
  for (const NodeChannel& c : io.outputs) {
    const bool measured = std::any_of(io.machine_measurements.begin(), io.machine_measurements.end(),
                                      [&](const std::string& field) { return field.rfind(c.channel + ".", 0) == 0; });
    if (measured) out.push_back(c.channel);
  }
  return out;
}

std::string describe_damage(const recorder::LogReader& r) {
  if (r.damaged_ranges().empty()) return "damaged";
  const recorder::DamagedRange& d = r.damaged_ranges().front();
  return "damaged at byte " + std::to_string(d.begin) + " (" + d.reason + ")";
}

}  // namespace

RecordedLog build_feed(const std::string& log, const NodeIo& io, const std::string& feed) {
  RecordedLog rec;
  InputIndex inputs;
  // The node's outputs, their bytes only where the feed carries them (machine measurements):
  // the comparison reads them again (recorded_outputs), while the node runs.
  std::vector<Output> outputs;
  std::vector<std::vector<input_ref_t>> named;  // what each output names
  const int tick = input_index(io, io.tick);
  const std::vector<std::string> measured = measured_channels(io);
  long tick_messages = 0;
  {
    recorder::LogReader reader(log);
    std::vector<input_ref_t> names;
    while (const recorder::LogEvent* ev = reader.next()) {
      if (reader.damaged_bytes() > 0) {
        rec.damage = describe_damage(reader);
        break;
      }
      const std::string ch(ev->channel);
      if (ch == channel::kSession && rec.session.empty()) {
        rec.session.assign(ev->data, ev->data + ev->size);
        continue;
      }
      const int in = input_index(io, ch);
      const bool out = io.is_output(ch);
      if (in < 0 && !out) continue;
      check_hash(log, *ev);
      if (in >= 0) {
        if (const auto h = utime_seq(ch, ev->data, ev->size)) {
          inputs.add({in, h->seq, h->utime}, ev->data, ev->size);
          if (in == tick) ++tick_messages;
        }
      }
      if (out) {
        const bool with_bytes = std::find(measured.begin(), measured.end(), ch) != measured.end();
        auto o = output_of(io, ch, ev->data, ev->size, with_bytes, &names);
        if (!o) continue;
        if (o->tick_seq < 0) {
          ++rec.unreplayable_outputs;
        } else {
          outputs.push_back(std::move(*o));
          named.push_back(std::move(names));
        }
      }
    }
    if (rec.damage.empty() && reader.damaged_bytes() > 0) rec.damage = describe_damage(reader);
  }
  if (tick_messages == 0) {
    throw NoInputsError(log + ": no " + io.tick + " (the channel " + io.node + " steps on): not a log of " + io.node + "'s inputs");
  }
  inputs.sort();
  // The steps, in the recorded order of their outputs (one node publishes a step's outputs
  // together); what each step's outputs name. A step without a tick output is one the node
  // answered with other outputs only (an observer refusing a tick: an event, no wrench), fed like
  // the others; the last step without one is where the log ended inside a step, not compared.
  // Grouped by sorting the outputs by step (then by their order), not by a map of steps.
  const auto step_of = [&](std::size_t i) { return Key{tick, outputs[i].tick_seq, outputs[i].tick_utime}; };
  std::vector<std::size_t> by_step(outputs.size());
  for (std::size_t i = 0; i < by_step.size(); ++i) by_step[i] = i;
  std::sort(by_step.begin(), by_step.end(), [&](std::size_t a, std::size_t b) {
    const Key ka = step_of(a), kb = step_of(b);
    return ka != kb ? ka < kb : a < b;
  });
  struct Step {
    std::size_t first = 0, count = 0;  // its outputs: by_step[first .. first + count)
    std::optional<std::size_t> tick_output;
  };
  std::vector<Step> steps;
  for (std::size_t j = 0; j < by_step.size(); ++j) {
    if (j == 0 || step_of(by_step[j]) != step_of(by_step[j - 1])) steps.push_back({j, 0, std::nullopt});
    Step& st = steps.back();
    ++st.count;
    if (outputs[by_step[j]].channel == io.tick_output) st.tick_output = by_step[j];
  }
  // Recorded order: by each step's first output.
  std::sort(steps.begin(), steps.end(), [&](const Step& a, const Step& b) { return by_step[a.first] < by_step[b.first]; });
  if (std::none_of(steps.begin(), steps.end(), [](const Step& st) { return st.tick_output.has_value(); })) {
    throw NoInputsError(log + ": no " + io.tick_output + " from " + io.node + " to replay against (a log recorded without " +
                        io.node + ")");
  }
  rec.compared_outputs = static_cast<long>(outputs.size());
  if (!steps.empty() && !steps.back().tick_output) {
    const Output& o = outputs[by_step[steps.back().first]];
    rec.unfed_step = {o.tick_seq, o.tick_utime};
    rec.compared_outputs -= static_cast<long>(steps.back().count);
    steps.pop_back();
  }

  recorder::LogWriter writer(feed);
  std::vector<std::optional<Key>> last_fed(io.inputs.size());
  auto feed_input = [&](const Key& k, const Output& named_by) {
    const auto bytes = inputs.find(k);
    if (!bytes) {
      throw InputError(log + ": " + named_by.channel + " seq " + std::to_string(named_by.seq) + " names " +
                       io.inputs[static_cast<std::size_t>(k.channel)].channel + " seq " + std::to_string(k.seq) +
                       ", which the log does not hold");
    }
    writer.write(k.utime, io.inputs[static_cast<std::size_t>(k.channel)].channel, bytes->first, bytes->second);
  };
  for (const Step& step : steps) {
    for (std::size_t j = step.first; j < step.first + step.count; ++j) {
      const std::size_t m = by_step[j];
      for (const input_ref_t& r : named[m]) {
        const int in = input_index(io, r.channel);
        if (in < 0 || in == tick) continue;
        const Key k{in, r.seq, r.utime};
        auto& last = last_fed[static_cast<std::size_t>(in)];
        if (last == k) continue;
        feed_input(k, outputs[m]);
        last = k;
      }
    }
    for (std::size_t j = step.first; j < step.first + step.count; ++j) {
      const Output& o = outputs[by_step[j]];
      if (!o.bytes.empty()) writer.write(o.utime, io.recorded_prefix + o.channel, o.bytes.data(), o.bytes.size());
    }
    const Output& ticked = outputs[step.tick_output.value_or(by_step[step.first])];
    feed_input({tick, ticked.tick_seq, ticked.tick_utime}, ticked);
    if (rec.steps == 0) rec.first_tick_utime = ticked.tick_utime;
    rec.last_tick_utime = ticked.tick_utime;
    ++rec.steps;
  }
  writer.close();
  return rec;
}

std::vector<Output> recorded_outputs(const std::string& log, const NodeIo& io, const RecordedLog& rec) {
  std::vector<Output> out;
  out.reserve(static_cast<std::size_t>(rec.compared_outputs));
  recorder::LogReader reader(log);
  while (const recorder::LogEvent* ev = reader.next()) {
    if (reader.damaged_bytes() > 0) break;  // where build_feed stopped
    const std::string ch(ev->channel);
    if (!io.is_output(ch)) continue;
    auto o = output_of(io, ch, ev->data, ev->size);
    if (!o || o->tick_seq < 0) continue;
    if (rec.unfed_step && rec.unfed_step->first == o->tick_seq && rec.unfed_step->second == o->tick_utime) continue;
    out.push_back(std::move(*o));
  }
  if (static_cast<long>(out.size()) != rec.compared_outputs) {
    throw InputError(log + ": changed while it was replayed (" + std::to_string(out.size()) + " outputs of " + io.node +
                     " on the second read, " + std::to_string(rec.compared_outputs) + " on the first)");
  }
  return out;
}

std::vector<Output> read_outputs(const std::string& log, const NodeIo& io) {
  std::vector<Output> out;
  recorder::LogReader reader(log);
  while (const recorder::LogEvent* ev = reader.next()) {
    if (!io.is_output(std::string(ev->channel))) continue;
    if (auto o = output_of(io, ev->channel, ev->data, ev->size)) out.push_back(std::move(*o));
  }
  return out;
}

}  // namespace zimp::replay
