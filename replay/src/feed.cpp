#include "zimp/replay/feed.hpp"

#include <map>
#include <optional>
#include <tuple>
#include <unordered_map>

#include "wire.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/error.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/log_writer.hpp"

namespace zimp::replay {
namespace {

using Key = std::tuple<std::string, std::int64_t, std::int64_t>;  // channel, seq, utime
struct KeyHash {
  std::size_t operator()(const Key& k) const {
    const std::size_t h = std::hash<std::string>{}(std::get<0>(k));
    return h ^ (std::hash<std::int64_t>{}(std::get<1>(k)) * 0x9e3779b97f4a7c15ULL) ^ std::hash<std::int64_t>{}(std::get<2>(k) << 1);
  }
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

std::optional<Output> output_of(const NodeIo& io, std::string_view channel, const std::uint8_t* data, std::size_t size) {
  const auto h = decode_header(channel, data, size);
  if (!h) return std::nullopt;
  if (channel == channel::kEvent && h->source != io.event_source) return std::nullopt;  // another node's
  Output o;
  o.channel = std::string(channel);
  o.bytes.assign(data, data + size);
  o.utime = h->utime;
  o.seq = h->seq;
  for (const input_ref_t& r : h->inputs) {
    if (r.channel == io.tick) {
      o.tick_seq = r.seq;
      o.tick_utime = r.utime;
      break;
    }
  }
  return o;
}

std::string describe_damage(const recorder::LogReader& r) {
  if (r.damaged_ranges().empty()) return "damaged";
  const recorder::DamagedRange& d = r.damaged_ranges().front();
  return "damaged at byte " + std::to_string(d.begin) + " (" + d.reason + ")";
}

}  // namespace

RecordedLog build_feed(const std::string& log, const NodeIo& io, const std::string& feed) {
  RecordedLog rec;
  // Every input message, by what names it: its bytes in one arena (offset, size).
  std::vector<std::uint8_t> arena;
  std::unordered_map<Key, std::pair<std::size_t, std::size_t>, KeyHash> inputs;
  arena.reserve(std::size_t{64} << 20);  // an hour-long log grows it; a minute's fits
  long tick_messages = 0;
  {
    recorder::LogReader reader(log);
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
      const bool in = io.is_input(ch), out = io.is_output(ch);
      if (!in && !out) continue;
      check_hash(log, *ev);
      if (in) {
        if (const auto h = utime_seq(ch, ev->data, ev->size)) {
          inputs[{ch, h->seq, h->utime}] = {arena.size(), ev->size};
          arena.insert(arena.end(), ev->data, ev->data + ev->size);
          if (ch == io.tick) ++tick_messages;
        }
      }
      if (out) {
        auto o = output_of(io, ch, ev->data, ev->size);
        if (!o) continue;
        if (o->tick_seq < 0) {
          ++rec.unreplayable_outputs;
        } else {
          rec.outputs.push_back(std::move(*o));
        }
      }
    }
    if (rec.damage.empty() && reader.damaged_bytes() > 0) rec.damage = describe_damage(reader);
  }
  if (tick_messages == 0) {
    throw NoInputsError(log + ": no " + io.tick + " (the channel " + io.node + " steps on): not a log of " + io.node + "'s inputs");
  }
  // The steps, in the recorded order of their outputs (one node publishes a step's outputs
  // together); what each step's outputs name. A step without a tick output is one the node
  // answered with other outputs only (an observer refusing a tick: an event, no wrench), fed like
  // the others; the last step without one is where the log ended inside a step, not compared.
  using StepKey = std::pair<std::int64_t, std::int64_t>;
  std::vector<StepKey> steps;
  std::map<StepKey, std::vector<std::size_t>> step_outputs;
  std::map<StepKey, std::size_t> tick_output_of;
  for (std::size_t i = 0; i < rec.outputs.size(); ++i) {
    const Output& o = rec.outputs[i];
    const StepKey k{o.tick_seq, o.tick_utime};
    auto& members = step_outputs[k];
    if (members.empty()) steps.push_back(k);
    members.push_back(i);
    if (o.channel == io.tick_output) tick_output_of[k] = i;
  }
  if (tick_output_of.empty()) {
    throw NoInputsError(log + ": no " + io.tick_output + " from " + io.node + " to replay against (a log recorded without " +
                        io.node + ")");
  }
  if (!steps.empty() && tick_output_of.count(steps.back()) == 0) steps.pop_back();

  recorder::LogWriter writer(feed);
  std::map<std::string, Key> last_fed;
  auto feed_input = [&](const Key& k, const Output& named_by) {
    const auto it = inputs.find(k);
    if (it == inputs.end()) {
      throw InputError(log + ": " + named_by.channel + " seq " + std::to_string(named_by.seq) + " names " + std::get<0>(k) +
                       " seq " + std::to_string(std::get<1>(k)) + ", which the log does not hold");
    }
    writer.write(std::get<2>(k), std::get<0>(k), arena.data() + it->second.first, it->second.second);
  };
  std::map<StepKey, bool> fed;
  for (const StepKey& step : steps) {
    const auto& members = step_outputs[step];
    for (std::size_t m : members) {
      const Output& o = rec.outputs[m];
      const auto h = decode_header(o.channel, o.bytes.data(), o.bytes.size());
      for (const input_ref_t& r : h->inputs) {
        if (r.channel == io.tick || !io.is_input(r.channel)) continue;
        const Key k{r.channel, r.seq, r.utime};
        auto last = last_fed.find(r.channel);
        if (last != last_fed.end() && last->second == k) continue;
        feed_input(k, o);
        last_fed[r.channel] = k;
      }
    }
    for (std::size_t m : members) {
      const Output& o = rec.outputs[m];
      for (const std::string& field : io.machine_measurements) {
        if (field.rfind(o.channel + ".", 0) == 0) {
          writer.write(o.utime, io.recorded_prefix + o.channel, o.bytes.data(), o.bytes.size());
          break;
        }
      }
    }
    const auto t = tick_output_of.find(step);
    feed_input({io.tick, step.first, step.second}, rec.outputs[t != tick_output_of.end() ? t->second : members.front()]);
    fed[step] = true;
    if (rec.steps == 0) rec.first_tick_utime = step.second;
    rec.last_tick_utime = step.second;
    ++rec.steps;
  }
  writer.close();
  // Outputs of a step not fed (the log ends inside it) are not compared.
  std::vector<Output> kept;
  kept.reserve(rec.outputs.size());
  for (Output& o : rec.outputs) {
    if (fed.count({o.tick_seq, o.tick_utime}) != 0) kept.push_back(std::move(o));
  }
  rec.outputs = std::move(kept);
  return rec;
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
