// `zimp replay`: one log through a node, or the golden suite (README.md).
#include <CLI/CLI.hpp>
#include <iostream>

#include "zimp/common/error.hpp"
#include "zimp/common/json.hpp"
#include "zimp/replay/replay.hpp"
#include "zimp/replay/play.hpp"
#include "zimp/replay/resim.hpp"
#include "zimp/replay/verbs.hpp"

namespace zimp::replay {
namespace {

struct ReplayArgs {
  std::string log, node = "zimp-controller", config, out, suite, report;
  std::string config_node;  // the node --config is for: --node's (in a suite of every node too)
  std::vector<std::string> tolerances, ignores;
  bool json = false, update = false, compare_measurements = false, resim = false;
  InProcessRunner in_process;
  bool play = false;
  PlayOptions play_options;
};

ReplayOptions options_for(const ReplayArgs& a, const std::string& log, const std::string& node) {
  ReplayOptions o;
  o.log = log;
  o.node = node;
  o.config = node == a.config_node ? a.config : "";  // the other nodes of a suite: their recorded configs
  o.out = a.out;
  o.compare_measurements = a.compare_measurements;
  if (!a.json) o.notes = &std::cerr;  // in JSON: recorded_build, replay_build
  for (const std::string& t : a.tolerances) o.rules.push_back(parse_tolerance(t));
  for (const std::string& f : a.ignores) o.rules.push_back({f, true});
  return o;
}

int run_one(const ReplayArgs& a) {
  const ReplayResult r = run_replay(options_for(a, a.log, a.node));
  if (!a.report.empty()) write_report(r, a.report);
  if (a.json) {
    print_json(to_json(r));
  } else {
    std::cout << describe(r);
  }
  if (!r.damage.empty()) {
    throw InputError(a.log + ": " + r.damage + ": replayed the " + std::to_string(r.steps) + " steps before it");
  }
  return r.identical() ? kExitOk : kExitFailed;
}

int run_resim(const ReplayArgs& a) {
  ResimOptions o;
  o.log = a.log;
  o.config = a.config;
  o.out_dir = a.out;
  o.in_process = a.in_process;
  const ResimResult r = run_resim(o);
  if (a.json) {
    print_json(to_json(r));
  } else {
    std::cout << describe(r);
  }
  return r.identical() ? kExitOk : kExitFailed;
}

int run_play(ReplayArgs& a) {
  a.play_options.log = a.log;
  const PlayResult r = play(a.play_options);
  if (a.json) {
    print_json({{"published", r.published}, {"log_span_s", r.log_span_s}, {"wall_time_s", r.wall_time_s},
                {"stopped_by_signal", r.stopped_by}});
  } else {
    std::cout << "zimp replay --play: " << r.published << " messages, " << r.log_span_s << " s of log in " << r.wall_time_s
              << " s\n";
  }
  return kExitOk;
}

int run_suite(const ReplayArgs& a) {
  const std::vector<std::string> logs = suite_logs(a.suite);
  const std::vector<std::string> nodes = a.node.empty() ? known_nodes() : std::vector<std::string>{a.node};
  nlohmann::json sessions = nlohmann::json::array();
  bool all_identical = true;
  for (const std::string& log : logs) {
    for (const std::string& node : nodes) {
      ReplayResult r;
      try {
        r = run_replay(options_for(a, log, node));
      } catch (const NoInputsError&) {
        continue;  // this node has no inputs in this log
      }
      if (!r.damage.empty()) throw InputError(log + ": " + r.damage + " (a golden must be intact)");
      all_identical = all_identical && r.identical();
      if (a.update && !r.identical()) rewrite_outputs(log, r, describe_node(node).tick_output);
      if (a.json) {
        sessions.push_back(to_json(r));
      } else {
        std::cout << (a.update ? (r.identical() ? "unchanged: " : "updated: ") : "") << describe(r) << std::flush;
      }
    }
  }
  if (a.json) print_json({{"identical", all_identical}, {"updated", a.update && !all_identical}, {"sessions", sessions}});
  return all_identical || a.update ? kExitOk : kExitFailed;
}

}  // namespace

void register_replay_verb(CLI::App& app, int& exit_code, InProcessRunner in_process) {
  auto args = std::make_shared<ReplayArgs>();
  args->in_process = std::move(in_process);
  CLI::App* sub = app.add_subcommand(
      "replay",
      "replay a log through a node binary (its replay mode: the inputs each recorded output names, time from the log) "
      "and compare its outputs with the recorded ones, bit for bit by default; exit 1 on a difference (README: replay/)");
  sub->add_option("log", args->log, "the recorded log (.lcmlog or .lcmlog.zst)");
  sub->add_option("--node", args->node, "the node binary to replay (known: zimp-controller, zimp-observer)")->capture_default_str();
  sub->add_option("--config", args->config, "replay with this config for --node (its --config; in a suite of every node, zimp-controller's) instead of the recorded one");
  sub->add_option("--out", args->out, "write the replayed log here (.zst: compressed); with --resim: the rerun session's folder");
  sub->add_flag("--resim", args->resim,
                "rerun LOG's simulated session closed loop (its recorded configs, --config replacing the controller's) and "
                "print both logs' zimp check verdicts side by side; exit 1 when they differ");
  sub->add_option("--tolerance", args->tolerances, "FIELD=ABS[,REL]: equal within max(ABS, REL*max(|a|,|b|)) (repeatable)");
  sub->add_option("--ignore", args->ignores, "FIELD (CHANNEL.field or field): not compared (repeatable)");
  sub->add_flag("--compare-measurements", args->compare_measurements,
                "compare the fields the node lists as machine measurements too (ZIMP_PLAN.solve_time_s)");
  sub->add_option("--report", args->report,
                  "write DIR/index.html: the first divergence, the summary, recorded and replayed values around it");
  sub->add_flag("--play", args->play, "republish LOG on LCM paced by message utime (for lcm-spy or a live node)");
  sub->add_option("--speed", args->play_options.speed, "with --play: message time per wall time")->capture_default_str();
  sub->add_flag("--loop", args->play_options.loop, "with --play: start again at the end");
  sub->add_option("--start", args->play_options.start_s, "with --play: from this many seconds after the first message");
  sub->add_option("--end", args->play_options.end_s, "with --play: up to this many seconds after the first message");
  sub->add_option("--channels", args->play_options.channels, "with --play: ECMAScript regex of the channels to publish");
  sub->add_option("--lcm-url", args->play_options.lcm_url, "with --play: LCM URL (default: common's)");
  sub->add_option("--suite", args->suite, "replay every golden log in this folder through every known node");
  sub->add_flag("--update", args->update, "with --suite: rewrite each golden's outputs with this build's, saying what changed");
  sub->add_flag("--json", args->json, "one JSON document on stdout");
  sub->callback([args, &exit_code, sub] {
    exit_code = run_reporting_errors("zimp replay", [&] {
      if (args->suite.empty() == args->log.empty()) throw InputError("zimp replay: give either LOG or --suite DIR");
      if (args->update && args->suite.empty()) throw InputError("zimp replay: --update needs --suite");
      if (args->play) {
        if (args->log.empty()) throw InputError("zimp replay: --play needs LOG");
        return run_play(*args);
      }
      if (args->resim) {
        if (args->log.empty()) throw InputError("zimp replay: --resim needs LOG");
        return run_resim(*args);
      }
      args->config_node = args->node;
      if (!args->suite.empty()) {
        if (sub->count("--node") == 0) args->node.clear();  // every known node
        return run_suite(*args);
      }
      return run_one(*args);
    });
  });
}

}  // namespace zimp::replay
