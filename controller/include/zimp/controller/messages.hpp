#pragma once
// Small builders for the LCM messages the controller publishes.

#include <string>
#include <vector>

#include "zimp/aliengo_state_t.hpp"
#include "zimp/event_t.hpp"
#include "zimp/input_ref_t.hpp"

namespace zimp::controller {

input_ref_t ref(const std::string& channel, int64_t seq, int64_t utime);
input_ref_t state_ref(const aliengo_state_t& s);

event_t make_event(int64_t seq, int64_t utime, const std::string& kind, const std::string& text,
                   const std::vector<input_ref_t>& inputs, double value = 0.0);

// Any zimp message with `n_inputs` / `inputs`.
template <typename Msg>
void set_inputs(Msg& m, const std::vector<input_ref_t>& inputs) {
  m.inputs = inputs;
  m.n_inputs = static_cast<int32_t>(inputs.size());
}

}  // namespace zimp::controller
