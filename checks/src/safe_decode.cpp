#include "zimp/checks/safe_decode.hpp"

#include <new>
#include <stdexcept>

namespace zimp::checks {
namespace {

constexpr std::size_t kMinInputRef = 4 + 1 + 8 + 8;  // empty channel string, seq, utime

std::int64_t be_int32(const std::uint8_t* p) {
  return static_cast<std::int32_t>((std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
                                   std::uint32_t{p[3]});
}

// A count at `offset` that needs at least `element` bytes per item after it.
bool count_fits(const std::uint8_t* d, std::size_t size, std::size_t offset, std::size_t element) {
  if (offset + 4 > size) return false;
  const std::int64_t n = be_int32(d + offset);
  return n >= 0 && static_cast<std::size_t>(n) * element <= size - offset - 4;
}

// Skips an LCM string at `offset` (int32 length including the NUL, then the bytes).
bool skip_string(const std::uint8_t* d, std::size_t size, std::size_t& offset) {
  if (offset + 4 > size) return false;
  const std::int64_t n = be_int32(d + offset);
  if (n < 0 || static_cast<std::size_t>(n) > size - offset - 4) return false;
  offset += 4 + static_cast<std::size_t>(n);
  return true;
}

// Types whose only array is the trailing `inputs`: its count sits just before it, at the
// encoded size of an empty message minus 4.
template <typename T>
bool trailing_inputs_fit(const std::uint8_t* d, std::size_t size) {
  T empty{};
  empty.n_inputs = 0;
  return count_fits(d, size, static_cast<std::size_t>(empty.getEncodedSize()) - 4, kMinInputRef);
}

bool counts_fit(const aliengo_state_t*, const std::uint8_t* d, std::size_t s) { return trailing_inputs_fit<aliengo_state_t>(d, s); }
bool counts_fit(const aliengo_command_t*, const std::uint8_t* d, std::size_t s) { return trailing_inputs_fit<aliengo_command_t>(d, s); }
bool counts_fit(const wrench_t*, const std::uint8_t* d, std::size_t s) { return trailing_inputs_fit<wrench_t>(d, s); }
bool counts_fit(const sim_truth_t*, const std::uint8_t* d, std::size_t s) { return trailing_inputs_fit<sim_truth_t>(d, s); }
bool counts_fit(const arm_state_t*, const std::uint8_t*, std::size_t) { return true; }  // fixed size
bool counts_fit(const gait_t*, const std::uint8_t* d, std::size_t s) {
  std::size_t o = 8 + 8 + 8;  // hash, utime, seq
  return skip_string(d, s, o) && count_fits(d, s, o + 8 + 8 + 8 + 4 + 4 * 8 + 4 * 3 * 8, kMinInputRef);
}
bool counts_fit(const event_t*, const std::uint8_t* d, std::size_t s) {
  std::size_t o = 8 + 8 + 8;
  return skip_string(d, s, o) && skip_string(d, s, o) && skip_string(d, s, o) && count_fits(d, s, o + 8, kMinInputRef);
}
bool counts_fit(const plan_t*, const std::uint8_t* d, std::size_t s) {
  std::size_t o = 8 + 8 + 8 + 1;  // hash, utime, seq, solver_status
  if (!skip_string(d, s, o)) return false;
  o += 4 + 8 + 8;  // iterations, solve_time_s, dt
  constexpr std::size_t kNode = (12 + 12 + 6 + 2 + 1 + 1) * 8 + 4;  // grf, base, arm, zmp, margin, slack, contact
  return count_fits(d, s, o, kNode);  // n_inputs follows the nodes; LCM bounds-checks what is left
}
bool counts_fit(const session_t*, const std::uint8_t*, std::size_t) { return true; }  // guarded by the catch below

}  // namespace

template <typename T>
bool safe_decode(const void* data, std::size_t size, T& out) {
  const auto* d = static_cast<const std::uint8_t*>(data);
  if (size < 8 || !counts_fit(static_cast<const T*>(nullptr), d, size)) return false;
  try {
    return out.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size);
  } catch (const std::bad_alloc&) {
    return false;
  } catch (const std::length_error&) {
    return false;
  }
}

template bool safe_decode(const void*, std::size_t, aliengo_state_t&);
template bool safe_decode(const void*, std::size_t, aliengo_command_t&);
template bool safe_decode(const void*, std::size_t, arm_state_t&);
template bool safe_decode(const void*, std::size_t, wrench_t&);
template bool safe_decode(const void*, std::size_t, sim_truth_t&);
template bool safe_decode(const void*, std::size_t, gait_t&);
template bool safe_decode(const void*, std::size_t, event_t&);
template bool safe_decode(const void*, std::size_t, plan_t&);
template bool safe_decode(const void*, std::size_t, session_t&);

}  // namespace zimp::checks
