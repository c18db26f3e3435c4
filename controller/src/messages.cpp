#include "zimp/controller/messages.hpp"

#include "zimp/channels.hpp"

namespace zimp::controller {

input_ref_t ref(const std::string& channel, int64_t seq, int64_t utime) {
  input_ref_t r;
  r.channel = channel;
  r.seq = seq;
  r.utime = utime;
  return r;
}

input_ref_t state_ref(const aliengo_state_t& s) { return ref(channel::kAliengoState, s.seq, s.utime); }

event_t make_event(int64_t seq, int64_t utime, const std::string& kind, const std::string& text,
                   const std::vector<input_ref_t>& inputs, double value) {
  event_t e;
  e.utime = utime;
  e.seq = seq;
  e.source = "zimp-controller";
  e.kind = kind;
  e.text = text;
  e.value = value;
  set_inputs(e, inputs);
  return e;
}

}  // namespace zimp::controller
