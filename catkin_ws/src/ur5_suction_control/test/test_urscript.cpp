// URScript backend against a loopback fake UR controller: the fake parses the scripts
// sent to its "30002" port (movej / movel / set_digital_out / stopj), moves its joints
// and streams real-time packets on its "30003" port; it drops the state link once.
#include <gtest/gtest.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <atomic>
#include <mutex>
#include <algorithm>
#include <regex>
#include <sstream>
#include <thread>
#include "ur5_suction_control/urscript_backend.h"

using namespace ur5sc;

namespace {
int listenLocal(int& port) {
  int fd = socket(AF_INET, SOCK_STREAM, 0);
  int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a));
  listen(fd, 4);
  socklen_t len = sizeof(a);
  getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  port = ntohs(a.sin_port);
  return fd;
}

class FakeUr {
 public:
  std::atomic<bool> stop{false}, seal{true};
  std::atomic<int> drop_after_packets{-1};  // close the state link once after N packets
  std::mutex mu;
  JointVector q = JointVector::Zero(), target = JointVector::Zero();
  uint64_t outputs = 0;
  std::vector<std::string> commands;
  int script_port = 0, rt_port = 0;
  FakeUr() {
    sfd_ = listenLocal(script_port);
    rfd_ = listenLocal(rt_port);
    ts_ = std::thread([this] { scriptLoop(); });
    tr_ = std::thread([this] { rtLoop(); });
  }
  ~FakeUr() {
    stop = true;
    shutdown(sfd_, SHUT_RDWR);
    shutdown(rfd_, SHUT_RDWR);
    close(sfd_);
    close(rfd_);
    ts_.join();
    tr_.join();
  }
  std::vector<std::string> cmds() { std::lock_guard<std::mutex> l(mu); return commands; }

 private:
  void handle(const std::string& line) {
    static const std::regex mv(R"((movej|movel)\(\[([^\]]*)\], a=([0-9.e+-]+), v=([0-9.e+-]+)\))");
    static const std::regex io(R"(set_digital_out\((\d+), (True|False)\))");
    std::smatch m;
    std::lock_guard<std::mutex> l(mu);
    if (std::regex_search(line, m, mv)) {
      std::stringstream ss(m[2].str());
      std::string tok;
      int i = 0;
      while (std::getline(ss, tok, ',') && i < 6) target[i++] = std::stod(tok);
      commands.push_back(m[1].str());
    } else if (std::regex_search(line, m, io)) {
      const int n = std::stoi(m[1].str());
      if (m[2].str() == "True") outputs |= (1u << n); else outputs &= ~(1u << n);
      commands.push_back("set_digital_out");
    } else if (line.find("stopj") != std::string::npos) {
      target = q;
      commands.push_back("stopj");
    }
  }
  void scriptLoop() {
    while (!stop) {
      int c = accept(sfd_, nullptr, nullptr);
      if (c < 0) return;
      std::string buf;
      char tmp[4096];
      while (!stop) {
        ssize_t n = recv(c, tmp, sizeof(tmp), 0);
        if (n <= 0) break;
        buf.append(tmp, n);
        size_t p;
        while ((p = buf.find('\n')) != std::string::npos) {
          handle(buf.substr(0, p));
          buf.erase(0, p + 1);
        }
      }
      close(c);
    }
  }
  void rtLoop() {
    int sent = 0;
    while (!stop) {
      int c = accept(rfd_, nullptr, nullptr);
      if (c < 0) return;
      double t = 0;
      while (!stop) {
        RtState s;
        {
          std::lock_guard<std::mutex> l(mu);
          const JointVector d = target - q;
          const double step = 3.0 * 0.008;  // 3 rad/s
          const double mx = d.cwiseAbs().maxCoeff();
          JointVector v = JointVector::Zero();
          if (mx > 1e-12) {
            const JointVector dq = mx > step ? JointVector(d * (step / mx)) : d;
            q += dq;
            v = dq / 0.008;
          }
          s.q_actual = q;
          s.qd_actual = v;
          s.digital_outputs = outputs;
          s.digital_inputs = (seal && (outputs & 1u)) ? 1u : 0u;  // vacuum switch on DI0
        }
        s.time = (t += 0.008);
        const auto pkt = encodeRtPacket(s);
        if (send(c, pkt.data(), pkt.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(pkt.size())) break;
        if (++sent == drop_after_packets) {
          drop_after_packets = -1;
          break;  // drop the link
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(8));
      }
      close(c);
    }
  }
  int sfd_, rfd_;
  std::thread ts_, tr_;
};

Trajectory move(const std::string& name, const JointVector& a, const JointVector& b, bool cart) {
  Trajectory t;
  t.name = name;
  t.cartesian = cart;
  t.t = {0.0, 1.0};
  t.q = {a, b};
  t.qd = t.qdd = {JointVector::Zero(), JointVector::Zero()};
  t.move_speed = 1.0;
  t.move_accel = 2.0;
  return t;
}
}  // namespace

TEST(RtPacket, RoundTripAtDocumentedOffsets) {
  RtState s;
  s.q_actual << 0.1, -1.2, 1.3, -1.4, -1.5, 0.6;
  s.qd_actual << 0.01, 0.02, 0.03, 0.04, 0.05, 0.06;
  s.digital_inputs = 5;
  const auto b = encodeRtPacket(s);
  ASSERT_EQ(b.size(), 1060u);
  EXPECT_EQ(b[2], 0x04);  // 1060 = 0x424, big endian
  EXPECT_EQ(b[3], 0x24);
  // q_actual[0] = 0.1 big-endian at byte 252: 0x3FB999999999999A
  EXPECT_EQ(b[252], 0x3F);
  EXPECT_EQ(b[253], 0xB9);
  EXPECT_EQ(b[259], 0x9A);
  RtState r;
  ASSERT_TRUE(parseRtPacket(b.data(), b.size(), r));
  EXPECT_EQ(r.q_actual, s.q_actual);
  EXPECT_EQ(r.qd_actual, s.qd_actual);
  EXPECT_EQ(r.digital_inputs, 5u);
  EXPECT_FALSE(parseRtPacket(b.data(), 500, r));  // size field mismatch
}

TEST(UrScript, MovesIoReconnectAndSealLoss) {
  FakeUr fake;
  UrScriptConfig c;
  c.host = "127.0.0.1";
  c.script_port = fake.script_port;
  c.rt_port = fake.rt_port;
  c.reconnect_interval = 0.05;
  UrScriptBackend ur(c);
  ASSERT_TRUE(ur.waitForState(2.0));
  JointVector goal;
  goal << 0.3, -0.4, 0.5, -0.2, 0.1, 0.2;
  fake.drop_after_packets = 20;  // the state link drops mid-move
  ExecOptions o;
  o.timeout = 5.0;
  Status s = ur.execute(move("j", JointVector::Zero(), goal, false), o);
  ASSERT_TRUE(s.ok) << s.cause << " " << s.detail;
  EXPECT_LT((ur.jointPositions() - goal).cwiseAbs().maxCoeff(), 0.002);
  EXPECT_GE(ur.reconnects(), 1);
  // movel + vacuum: the switch closes, pressure reported.
  ASSERT_TRUE(ur.setVacuum(true, VacuumContext()).ok);
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  EXPECT_GT(ur.vacuumPressure(), 30000.0);
  JointVector g2 = goal;
  g2[1] -= 0.3;
  s = ur.execute(move("l", goal, g2, true), o);
  ASSERT_TRUE(s.ok) << s.detail;
  // Seal lost in transport: the backend stops the arm (stopj) and says so.
  JointVector g3 = g2;
  g3[0] += 2.0;
  ExecOptions mon = o;
  mon.monitor_vacuum = true;
  mon.min_pressure = 30000.0;
  std::thread breaker([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    fake.seal = false;
  });
  s = ur.execute(move("transport", g2, g3, false), mon);
  breaker.join();
  EXPECT_EQ(s.cause, "seal_lost");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_GT((ur.jointPositions() - g3).cwiseAbs().maxCoeff(), 0.3);  // stopped short
  const auto cmds = fake.cmds();
  EXPECT_EQ(std::count(cmds.begin(), cmds.end(), "movej"), 2);
  EXPECT_EQ(std::count(cmds.begin(), cmds.end(), "movel"), 1);
  EXPECT_EQ(std::count(cmds.begin(), cmds.end(), "set_digital_out"), 1);
  EXPECT_EQ(cmds.back(), "stopj");
}

TEST(UrScript, UnreachableControllerTimesOut) {
  int port;
  int fd = listenLocal(port);  // accepts nothing useful: never sends state
  UrScriptConfig c;
  c.host = "127.0.0.1";
  c.script_port = port;
  c.rt_port = port;
  UrScriptBackend ur(c);
  EXPECT_FALSE(ur.waitForState(0.3));
  ExecOptions o;
  o.timeout = 0.3;
  const Status s = ur.execute(move("j", JointVector::Zero(), JointVector::Constant(0.1), false), o);
  EXPECT_EQ(s.cause, "timeout");
  close(fd);
}
