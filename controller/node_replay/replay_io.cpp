#include "replay_io.hpp"

#include "zimp/common/build_id.hpp"
#include "zimp/common/error.hpp"

namespace zimp::node_replay {

std::string describe_io(const NodeDescription& d) {
  const nlohmann::json doc = {{"node", d.node},
                              {"build", {{"version", project_version()}, {"git_commit", git_commit()}, {"float_flags", float_flags()}}},
                              {"event_source", d.event_source},
                              {"tick", d.tick},
                              {"inputs", d.inputs},
                              {"outputs", d.outputs},
                              {"tick_output", d.tick_output},
                              {"machine_measurements", d.machine_measurements},
                              {"recorded_prefix", kRecordedPrefix},
                              {"config_options", d.config_options},
                              {"replay_options", {"--replay-feed", "--replay-out"}}};
  return doc.dump(2);
}

ReplayFiles::ReplayFiles(const std::string& feed_path, const std::string& out_path) : feed_(feed_path, "r"), out_(out_path, "w") {
  if (!feed_.good()) throw InputError("--replay-feed '" + feed_path + "': cannot open");
  if (!out_.good()) throw InputError("--replay-out '" + out_path + "': cannot create");
}

void ReplayFiles::write_bytes(const char* channel, std::int64_t utime, std::string& bytes) {
  lcm::LogEvent ev;
  ev.eventnum = 0;
  ev.timestamp = utime;
  ev.channel = channel;
  ev.datalen = static_cast<int32_t>(bytes.size());
  ev.data = bytes.data();
  if (out_.writeEvent(&ev) != 0) throw InputError("--replay-out: cannot write");
}

}  // namespace zimp::node_replay
