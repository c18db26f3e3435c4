#pragma once
// Sample logs for the recorder tests: zimp messages of several types (with strings and
// variable-length arrays) mixed with raw, non-zimp payloads, and where each event lies.

#include <cstdint>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "zimp/channels.hpp"
#include "zimp/recorder/log_format.hpp"
#include "zimp/recorder/log_reader.hpp"
#include "zimp/recorder/log_writer.hpp"

namespace zimp::test {

struct SampleEvent {
  std::string channel;
  std::int64_t timestamp_us = 0;
  std::vector<std::uint8_t> data;
  std::uint64_t offset = 0;  // where the writer puts it
  std::uint64_t end() const { return offset + recorder::kEventHeaderBytes + channel.size() + data.size(); }
};

template <typename Msg>
std::vector<std::uint8_t> encode(const Msg& m) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  return buf;
}

// n events cycling through arm state, event (strings + inputs), wrench and a raw payload.
inline std::vector<SampleEvent> sample_events(int n, std::uint32_t seed = 1) {
  std::mt19937 rng(seed);
  std::vector<SampleEvent> out;
  std::uint64_t offset = 0;
  for (int i = 0; i < n; ++i) {
    SampleEvent e;
    e.timestamp_us = 1'000'000 + 2000 * i;
    const std::int64_t utime = 5'000'000 + 2000 * i;
    switch (i % 4) {
      case 0: {
        arm_state_t m{};
        m.utime = utime;
        m.seq = i / 4;
        m.q[0] = 0.1 * i;
        e.channel = channel::kArmState;
        e.data = encode(m);
        break;
      }
      case 1: {
        event_t m{};
        m.utime = utime;
        m.seq = i / 4;
        m.source = "test";
        m.kind = "marker";
        m.text = std::string(static_cast<std::size_t>(rng() % 40), 'x');
        m.inputs = {input_ref_t{"ARM_STATE", i, utime}};
        m.n_inputs = 1;
        e.channel = channel::kEvent;
        e.data = encode(m);
        break;
      }
      case 2: {
        wrench_t m{};
        m.utime = utime;
        m.seq = i / 4;
        m.force[2] = -9.81 * i;
        e.channel = channel::kWrench;
        e.data = encode(m);
        break;
      }
      default: {
        e.channel = "RAW_BYTES";
        e.data.resize(rng() % 300);
        for (auto& b : e.data) b = static_cast<std::uint8_t>(rng());
        break;
      }
    }
    e.offset = offset;
    offset = e.end();
    out.push_back(std::move(e));
  }
  return out;
}

inline void write_log(const std::string& path, const std::vector<SampleEvent>& events, bool compress = false) {
  recorder::LogWriter w(path, compress);
  for (const auto& e : events) w.write(e.timestamp_us, e.channel, e.data.data(), e.data.size());
  w.close();
}

struct ReadEvent {
  std::string channel;
  std::int64_t timestamp_us;
  std::vector<std::uint8_t> data;
  std::uint64_t offset;
};

inline std::vector<ReadEvent> read_all(recorder::LogReader& r) {
  std::vector<ReadEvent> out;
  while (const auto* ev = r.next()) {
    out.push_back({std::string(ev->channel), ev->timestamp_us, std::vector<std::uint8_t>(ev->data, ev->data + ev->size), ev->offset});
  }
  return out;
}

inline std::vector<ReadEvent> read_all(const std::string& path) {
  recorder::LogReader r(path);
  return read_all(r);
}

inline std::vector<char> file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void put_file_bytes(const std::string& path, const std::vector<char>& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

inline bool same(const SampleEvent& a, const ReadEvent& b) {
  return a.channel == b.channel && a.timestamp_us == b.timestamp_us && a.data == b.data;
}

}  // namespace zimp::test
