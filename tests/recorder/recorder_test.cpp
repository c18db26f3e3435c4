// The recorder on loopback: zero loss and exact counts, gaps from skipped seq, clean stops on
// SIGINT/SIGTERM, repair after SIGKILL, splitting with compression, channel selection, quota.
#include <gtest/gtest.h>

#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "../../recorder/src/message_queue.hpp"
#include "../../recorder/src/socket_drops.hpp"
#include "../cli/run_command.hpp"
#include "log_fixtures.hpp"
#include "zimp/channels.hpp"
#include "zimp/common/lcm_url.hpp"
#include "zimp/event_t.hpp"
#include "process.hpp"
#include "zimp/recorder/log_tools.hpp"
#include "zimp/recorder/recorder.hpp"

namespace zimp::test {
namespace {

const std::string kZimp = ZIMP_BINARY;
const std::string kLoadgen = ZIMP_LOADGEN;

nlohmann::json run_loadgen(const std::string& url, double rate, double duration, std::vector<std::string> extra = {}) {
  std::string cmd = kLoadgen + " --lcm-url '" + url + "' --rate " + std::to_string(rate) + " --duration " + std::to_string(duration);
  for (const auto& e : extra) cmd += " " + e;
  const auto r = run_command(cmd);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

nlohmann::json info_json(const std::string& path) {
  const auto r = run_command(kZimp + " log info --json " + path);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

Process start_record(const std::string& dir, const std::string& url, const std::string& log, std::vector<std::string> extra = {}) {
  std::vector<std::string> argv = {kZimp, "record", "--lcm-url", url, "-o", log, "--status-interval", "1"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  Process p = spawn(argv, dir + "/record.out", dir + "/record.err");
  sleep_s(0.7);  // subscribed before the publisher starts
  return p;
}

void expect_counts_match(const nlohmann::json& sent, const nlohmann::json& info) {
  for (const auto& [name, c] : sent["channels"].items()) {
    ASSERT_TRUE(info["channels"].contains(name)) << name;
    EXPECT_EQ(info["channels"][name]["count"], c["sent"]) << name;
  }
}

TEST(Recorder, TwentyThousandPerSecondForThreeSecondsLosesNothing) {
  const std::string dir = scratch_dir("rec_load");
  const auto port = LcmPortReservation::reserve();  // tests (and engineers) never hear each other
  const std::string url = port.url();
  Process rec = start_record(dir, url, dir + "/run.lcmlog");
  const auto sent = run_loadgen(url, 20000, 3);
  sleep_s(0.3);
  rec.signal(SIGINT);
  ASSERT_EQ(wait_exit(rec), 0) << slurp(rec.spec().stderr_path);
  const auto info = info_json(dir + "/run.lcmlog");
  // + the ZIMP_SESSION event and the recorder's own status events, one a second (it records the
  // bus it speaks on)
  ASSERT_TRUE(info["channels"].contains("ZIMP_RECORDER"));
  const int status_events = info["channels"]["ZIMP_RECORDER"]["count"].get<int>();
  EXPECT_GE(status_events, 2);
  EXPECT_EQ(info["events"], sent["sent"].get<int>() + 1 + status_events);
  EXPECT_EQ(info["damaged_bytes"], 0);
  expect_counts_match(sent, info);
  for (const auto& [name, c] : info["channels"].items()) EXPECT_EQ(c["gaps"], 0) << name;
  // The manifest agrees and the file matches its hash.
  const auto manifest = nlohmann::json::parse(slurp(dir + "/run.lcmlog.json"));
  EXPECT_EQ(manifest["events"], info["events"]);
  EXPECT_EQ(manifest["drops"], 0);
  EXPECT_EQ(manifest["gaps"], 0);
  EXPECT_EQ(run_command(kZimp + " log verify " + dir + "/run.lcmlog").exit_code, 0);
}

TEST(Recorder, ManifestReportsExactlyTheSkippedSequenceNumbers) {
  const std::string dir = scratch_dir("rec_gaps");
  recorder::RecorderOptions opt;
  const auto port = LcmPortReservation::reserve();
  opt.lcm_url = port.url();
  opt.output = dir + "/gaps.lcmlog";
  recorder::Recorder rec(opt);
  rec.start();
  sleep_s(0.2);
  const auto sent = run_loadgen(opt.lcm_url, 2000, 1,
                                {"--skip ARM_STATE:5", "--skip ARM_STATE:6", "--skip ARM_STATE:7", "--skip ZIMP_WRENCH:100",
                                 "--skip ALIENGO_STATE:0"});
  sleep_s(0.2);
  const nlohmann::json m = rec.stop();
  EXPECT_TRUE(m["error"].is_null());
  const auto& arm = m["channels"]["ARM_STATE"];
  EXPECT_EQ(arm["gaps"], 3);
  ASSERT_EQ(arm["gap_list"].size(), 1u);
  EXPECT_EQ(arm["gap_list"][0]["after_seq"], 4);
  EXPECT_EQ(arm["gap_list"][0]["missing"], 3);
  EXPECT_EQ(m["channels"]["ZIMP_WRENCH"]["gaps"], 1);
  EXPECT_EQ(m["channels"]["ZIMP_WRENCH"]["gap_list"][0]["after_seq"], 99);
  // seq 0 missing is invisible from seq alone (the first message seen is seq 1): not a gap.
  EXPECT_EQ(m["channels"]["ALIENGO_STATE"]["gaps"], 0);
  EXPECT_EQ(m["gaps"], 4);
  EXPECT_EQ(m["drops"], 0);
  expect_counts_match(sent, m);
  // The per-piece manifest beside the file says the same.
  const auto piece = nlohmann::json::parse(slurp(dir + "/gaps.lcmlog.json"));
  EXPECT_EQ(piece["channels"]["ARM_STATE"]["gaps"], 3);
}

// What the operator's terminal shows: the recorder's status as events on its channel, the last
// one (at the stop) with the manifest's count.
TEST(Recorder, PublishesItsStatusOnTheBusForTheOperator) {
  const std::string dir = scratch_dir("rec_status");
  recorder::RecorderOptions opt;
  const auto port = LcmPortReservation::reserve();
  opt.lcm_url = port.url();
  opt.output = dir + "/status.lcmlog";
  opt.status_channel = channel::kRecorderStatus;
  opt.status_period_s = 0.2;
  lcm::LCM listener(opt.lcm_url);
  ASSERT_TRUE(listener.good());
  std::vector<event_t> heard;
  struct Sink {
    std::vector<event_t>* out;
    void on(const lcm::ReceiveBuffer*, const std::string&, const event_t* m) { out->push_back(*m); }
  } sink{&heard};
  listener.subscribe(channel::kRecorderStatus, &Sink::on, &sink);
  recorder::Recorder rec(opt);
  rec.start();
  run_loadgen(opt.lcm_url, 1000, 1);
  const nlohmann::json m = rec.stop();
  for (int i = 0; i < 50; ++i) listener.handleTimeout(20);
  ASSERT_GE(heard.size(), 3u);
  for (const event_t& e : heard) {
    EXPECT_EQ(e.source, "zimp-record");
    EXPECT_EQ(e.kind, "recorder_status");
  }
  for (std::size_t i = 1; i < heard.size(); ++i) EXPECT_EQ(heard[i].seq, heard[i - 1].seq + 1);
  EXPECT_EQ(heard.back().text.rfind(std::to_string(m["events"].get<long>()) + " events, ", 0), 0u) << heard.back().text;
  EXPECT_NE(heard.back().text.find("0 dropped, 0 missing"), std::string::npos) << heard.back().text;
  EXPECT_EQ(heard.back().value, static_cast<double>(m["bytes"].get<std::uint64_t>()));
}

TEST(Recorder, SessionEventOpensTheLogWithConfigsAndNote) {
  const std::string dir = scratch_dir("rec_session");
  write_file(dir + "/arm.yaml", "arm:\n  mass: 1.5\n");
  const auto port = LcmPortReservation::reserve();  // tests (and engineers) never hear each other
  const std::string url = port.url();
  Process rec = start_record(dir, url, dir + "/s.lcmlog", {"--config", dir + "/arm.yaml", "--note", "first walk", "--source", "sim"});
  rec.signal(SIGTERM);
  ASSERT_EQ(wait_exit(rec), 0) << slurp(rec.spec().stderr_path);
  recorder::LogReader reader(dir + "/s.lcmlog");
  const auto* ev = reader.next();
  ASSERT_TRUE(ev);
  EXPECT_EQ(ev->channel, "ZIMP_SESSION");
  session_t s;
  ASSERT_EQ(s.decode(ev->data, 0, static_cast<int>(ev->size)), static_cast<int>(ev->size));
  EXPECT_EQ(s.note, "first walk");
  EXPECT_EQ(s.source, int8_t{session_t::SOURCE_SIM});
  EXPECT_EQ(s.piece, 0);
  ASSERT_EQ(s.configs.size(), 1u);
  EXPECT_EQ(s.configs[0].text, "arm:\n  mass: 1.5\n");
  EXPECT_EQ(s.configs[0].sha256.size(), 64u);
  ASSERT_GE(s.builds.size(), 1u);
  EXPECT_EQ(s.builds[0].binary, "zimp record");
  const auto manifest = nlohmann::json::parse(slurp(dir + "/s.lcmlog.json"));
  EXPECT_EQ(manifest["session_id"], s.session_id);
}

TEST(Recorder, SigkillThenRepairRecoversEveryCompleteEventAndLcmLogplayerReadsIt) {
  const std::string dir = scratch_dir("rec_kill");
  const auto port = LcmPortReservation::reserve();  // tests (and engineers) never hear each other
  const std::string url = port.url();
  Process rec = start_record(dir, url, dir + "/k.lcmlog");
  Process gen = spawn({kLoadgen, "--lcm-url", url, "--rate", "20000", "--duration", "3"}, dir + "/gen.out", dir + "/gen.err");
  sleep_s(1.5);
  rec.signal(SIGKILL);
  EXPECT_EQ(wait_exit(rec), 128 + SIGKILL);
  wait_exit(gen);

  recorder::LogReader reader(dir + "/k.lcmlog");
  const auto before = read_all(reader);
  ASSERT_GT(before.size(), 1000u);
  // Only a torn tail can be damaged: everything before the last complete event is intact.
  if (reader.damaged_bytes() > 0) {
    ASSERT_EQ(reader.damaged_range_count(), 1u);
    EXPECT_EQ(reader.damaged_ranges()[0].end, std::filesystem::file_size(dir + "/k.lcmlog"));
  }
  const auto rep = run_command(kZimp + " log repair " + dir + "/k.lcmlog " + dir + "/fixed.lcmlog --json");
  ASSERT_EQ(rep.exit_code, 0) << rep.err;
  EXPECT_EQ(nlohmann::json::parse(rep.out)["recovered_events"], before.size());
  const auto fixed = read_all(dir + "/fixed.lcmlog");
  ASSERT_EQ(fixed.size(), before.size());
  for (std::size_t i = 0; i < fixed.size(); ++i) ASSERT_EQ(fixed[i].data, before[i].data) << i;
  // Every seq up to the last recorded one is there: nothing was lost before the kill.
  const auto info = info_json(dir + "/fixed.lcmlog");
  for (const auto& [name, c] : info["channels"].items()) EXPECT_EQ(c["gaps"], 0) << name;

  // lcm-logplayer plays the repaired log through LCM's own file provider into a new log.
  const auto play = run_command("lcm-logplayer -s 1000 -l 'file://" + dir + "/played.lcmlog?mode=w' " + dir + "/fixed.lcmlog");
  ASSERT_EQ(play.exit_code, 0) << play.err;
  EXPECT_EQ(read_all(dir + "/played.lcmlog").size(), fixed.size());
}

TEST(Recorder, SplitsBySizeIntoCompressedPiecesEachAValidLog) {
  const std::string dir = scratch_dir("rec_split");
  const auto port = LcmPortReservation::reserve();  // tests (and engineers) never hear each other
  const std::string url = port.url();
  Process rec = start_record(dir, url, dir + "/p.lcmlog", {"--split-size", "1MB", "--compress"});
  const auto sent = run_loadgen(url, 5000, 2);
  sleep_s(0.3);
  rec.signal(SIGINT);
  ASSERT_EQ(wait_exit(rec), 0) << slurp(rec.spec().stderr_path);
  std::uint64_t total = 0;
  int pieces = 0;
  for (int i = 0;; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/p-%03d.lcmlog.zst", i);
    const std::string path = dir + name;
    if (!std::filesystem::exists(path)) break;
    ++pieces;
    const auto events = read_all(path);
    ASSERT_FALSE(events.empty());
    EXPECT_EQ(events[0].channel, "ZIMP_SESSION") << path;
    session_t s;
    s.decode(events[0].data.data(), 0, static_cast<int>(events[0].data.size()));
    EXPECT_EQ(s.piece, i);
    for (std::size_t e = 1; e < events.size(); ++e) total += events[e].channel == "ZIMP_RECORDER" ? 0 : 1;  // the status events
    EXPECT_EQ(run_command(kZimp + " log verify " + path).exit_code, 0) << path;
  }
  EXPECT_GE(pieces, 3);  // ~5.3 MB of messages in 1 MB pieces
  EXPECT_EQ(total, sent["sent"].get<std::uint64_t>());
  EXPECT_FALSE(std::filesystem::exists(dir + "/p-000.lcmlog"));  // the plain piece is gone
}

TEST(Recorder, RecordsOnlyTheSelectedChannels) {
  const std::string dir = scratch_dir("rec_select");
  const auto port = LcmPortReservation::reserve();  // tests (and engineers) never hear each other
  const std::string url = port.url();
  Process a = start_record(dir, url, dir + "/only.lcmlog", {"--channels", "ARM_.*|ZIMP_WRENCH"});
  Process b = spawn({kZimp, "record", "--lcm-url", url, "-o", dir + "/rest.lcmlog", "--channels", "ARM_.*|ZIMP_WRENCH", "--invert"},
                    dir + "/b.out", dir + "/b.err");
  sleep_s(0.5);
  const auto sent = run_loadgen(url, 2000, 0.5);
  sleep_s(0.2);
  a.signal(SIGINT);
  b.signal(SIGINT);
  ASSERT_EQ(wait_exit(a), 0);
  ASSERT_EQ(wait_exit(b), 0);
  const auto only = info_json(dir + "/only.lcmlog");
  std::set<std::string> names;
  for (const auto& [name, c] : only["channels"].items()) names.insert(name);
  EXPECT_EQ(names, (std::set<std::string>{"ARM_STATE", "ZIMP_SESSION", "ZIMP_WRENCH"}));
  const auto rest = info_json(dir + "/rest.lcmlog");
  EXPECT_FALSE(rest["channels"].contains("ARM_STATE"));
  EXPECT_EQ(rest["channels"]["ALIENGO_STATE"]["count"], sent["channels"]["ALIENGO_STATE"]["sent"]);
}

TEST(Recorder, DiskQuotaStopsCleanlyAndKeepsAValidLog) {
  const std::string dir = scratch_dir("rec_quota");
  const auto port = LcmPortReservation::reserve();  // tests (and engineers) never hear each other
  const std::string url = port.url();
  Process rec = start_record(dir, url, dir + "/q.lcmlog", {"--disk-quota", "200KB"});
  run_loadgen(url, 5000, 1);
  const int code = wait_exit(rec);  // stops on its own
  EXPECT_EQ(code, 1);
  const std::string err = slurp(rec.spec().stderr_path);
  EXPECT_NE(err.find("disk quota of 200000 bytes reached"), std::string::npos) << err;
  const auto info = info_json(dir + "/q.lcmlog");
  EXPECT_EQ(info["damaged_bytes"], 0);
  EXPECT_LE(std::filesystem::file_size(dir + "/q.lcmlog"), 200000u);
  EXPECT_GT(info["events"].get<int>(), 100);
  const auto manifest = nlohmann::json::parse(slurp(dir + "/q.lcmlog.json"));
  EXPECT_NE(manifest["closed_by"].get<std::string>().find("quota"), std::string::npos);
  EXPECT_EQ(manifest["events"], info["events"]);
}

TEST(Recorder, BadOptionsExitTwoNamingTheField) {
  const std::string dir = scratch_dir("rec_bad");
  auto r = run_command(kZimp + " record -o " + dir + "/x.lcmlog --channels '(' --duration 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("channels"), std::string::npos) << r.err;
  r = run_command(kZimp + " record -o " + dir + "/nodir/x.lcmlog --duration 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("nodir"), std::string::npos) << r.err;
  r = run_command(kZimp + " record -o " + dir + "/x.lcmlog --config " + dir + "/missing.yaml --duration 0.1");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("missing.yaml"), std::string::npos) << r.err;
}

TEST(MessageQueue, OverflowIsDroppedAndCountedPerChannel) {
  recorder::MessageQueue q(1 << 20);
  for (int i = 0; i < 100; ++i) q.push({0, "BIG", std::vector<std::uint8_t>(100000)});
  std::deque<recorder::QueuedMessage> items;
  std::map<std::string, std::uint64_t> drops;
  q.take(items, drops, std::chrono::milliseconds(0));
  EXPECT_EQ(items.size(), 10u);
  EXPECT_EQ(drops["BIG"], 90u);
  EXPECT_GE(q.peak_bytes(), 10u * 100000u);
}

TEST(SocketDrops, KernelDropsOnAFullSocketBufferAreSeen) {
  EXPECT_EQ(recorder::udpm_port("udpm://239.255.76.67:7668?ttl=0"), 7668);
  EXPECT_EQ(recorder::udpm_port("udpm://239.255.76.67"), 7667);
  EXPECT_FALSE(recorder::udpm_port("file:///tmp/x.lcmlog"));
  // A socket that never reads, with the smallest buffer: the kernel must drop most datagrams.
  const int rx = socket(AF_INET, SOCK_DGRAM, 0);
  const int tx = socket(AF_INET, SOCK_DGRAM, 0);
  int small = 1024;
  setsockopt(rx, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(rx, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  socklen_t len = sizeof addr;
  getsockname(rx, reinterpret_cast<sockaddr*>(&addr), &len);
  const int port = ntohs(addr.sin_port);
  EXPECT_EQ(recorder::socket_drops(port), std::optional<std::uint64_t>(0));
  char payload[512] = {};
  for (int i = 0; i < 200; ++i) sendto(tx, payload, sizeof payload, 0, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  const auto drops = recorder::socket_drops(port);
  ASSERT_TRUE(drops);
  EXPECT_GT(*drops, 100u);
  close(rx);
  close(tx);
}

TEST(LogWriter, FullDiskIsAClearError) {
  recorder::LogWriter w("/dev/full");
  std::vector<std::uint8_t> data(4096);
  EXPECT_THROW(
      {
        for (int i = 0; i < 1000; ++i) w.write(i, "X", data.data(), data.size());
        w.flush();
      },
      recorder::DiskFullError);
}

}  // namespace
}  // namespace zimp::test
