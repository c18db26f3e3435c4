#include "zimp/checks/log_check.hpp"

#include <memory>

#include "zimp/checks/log_events.hpp"
#include "zimp/safe_decode.hpp"
#include "zimp/checks/scenario_params.hpp"
#include "zimp/common/error.hpp"
#include "zimp/core/config.hpp"

namespace zimp::checks {
namespace {

const char* source_name(int8_t s) {
  switch (s) {
    case session_t::SOURCE_SIM: return "sim";
    case session_t::SOURCE_HARDWARE: return "hardware";
    case session_t::SOURCE_REPLAY: return "replay";
    default: return "unknown";
  }
}

// Decodes one event into T; false (and counted) when the bytes are not a T.
template <typename T>
bool decode(const RawEvent& e, T& out) {
  return safe_decode(e.data, static_cast<std::size_t>(e.size), out);
}

}  // namespace

LogCheckResult check_log(const LogCheckOptions& options) {
  LogCheckResult result;
  std::unique_ptr<SessionChecker> checker;
  std::vector<ConfigFile> session_configs;
  long long decode_errors = 0;
  std::string first_bad_channel;

  // The checker is made at the first event after ZIMP_SESSION (the first event of a log), so that
  // the session's own configs are known.
  auto make_checker = [&] {
    const SessionParams sp = resolve_session_params(session_configs, result.session.scenario, options.scenario_path,
                                                    options.config_dir);
    CheckParams cp;
    cp.robot = sp.robot;
    cp.arm = sp.arm;
    cp.payload_kg = options.payload_kg.value_or(sp.payload_kg);
    cp.thresholds = sp.thresholds;
    cp.record_series = options.record_series;
    result.payload_kg = cp.payload_kg;
    result.thresholds = cp.thresholds;
    result.session.scenario_text = sp.scenario_text;
    checker = std::make_unique<SessionChecker>(cp);
  };

  aliengo_state_t state;
  arm_state_t arm;
  aliengo_command_t command;
  plan_t plan;
  wrench_t wrench;
  sim_truth_t truth;
  event_t event;
  teleop_t teleop;
  long long states = 0;
  auto handle = [&](const RawEvent& e) -> bool {
    if (!checker && e.channel == channel::kSession) {
      session_t s;
      if (decode(e, s)) {
        result.session.session_id = s.session_id;
        result.session.scenario = s.scenario;
        result.session.source = source_name(s.source);
        for (const config_file_t& c : s.configs) session_configs.push_back({c.name, c.text});
      }
      return true;
    }
    if (!checker) make_checker();
    bool ok = true;
    if (e.channel == channel::kAliengoState) {
      if ((ok = decode(e, state))) {
        checker->consume(state);
        ++states;
      }
    } else if (e.channel == channel::kArmState) {
      if ((ok = decode(e, arm))) checker->consume(arm);
    } else if (e.channel == channel::kAliengoCommand) {
      if ((ok = decode(e, command))) checker->consume(command);
    } else if (e.channel == channel::kPlan) {
      if ((ok = decode(e, plan))) checker->consume(plan);
    } else if (e.channel == channel::kWrench) {
      if ((ok = decode(e, wrench))) checker->consume(wrench);
    } else if (e.channel == channel::kSimTruth) {
      if ((ok = decode(e, truth))) checker->consume(truth);
    } else if (e.channel == channel::kEvent) {
      if ((ok = decode(e, event))) checker->consume(event);
    } else if (e.channel == channel::kTeleop) {
      if ((ok = decode(e, teleop))) checker->consume(teleop);
    }
    if (!ok) {
      ++decode_errors;
      if (first_bad_channel.empty()) first_bad_channel = e.channel;
    }
    return true;
  };
  const RawReadStats raw = for_each_log_event(options.log_path, handle);
  if (!checker) make_checker();
  if (states == 0) throw InputError(options.log_path + ": channel ALIENGO_STATE: no messages (nothing to check)");

  result.stats = {raw.bytes, raw.events, decode_errors, raw.damaged_bytes, raw.damaged_ranges};
  if (raw.damaged_bytes > 0) {
    checker->warn(options.log_path + ": damaged: " + std::to_string(raw.damaged_bytes) + " of " + std::to_string(raw.bytes) +
                  " bytes in " + std::to_string(raw.damaged_ranges) + " range(s) belong to no intact event; checked the " +
                  std::to_string(raw.events) + " intact events");
  }
  if (decode_errors) {
    checker->warn(options.log_path + ": " + std::to_string(decode_errors) + " message(s) could not be decoded (first on " +
                  first_bad_channel + "); skipped");
  }
  result.verdict = checker->finish();
  result.series = checker->series();
  return result;
}

}  // namespace zimp::checks
