#include "server/request_handlers.h"

#include <gtest/gtest.h>

#include <deque>

#include "server/in_process_workers.h"

namespace barn {
namespace {

// The handlers over in-process workers, with every reply kept per peer.
class Harness {
 public:
  explicit Harness(int workers, ServerLimits limits = {})
      : workers_(workers),
        handlers_(workers_, limits, DataRoots({}),
                  [this](const std::string& peer, std::string reply) {
                    replies_[peer].push_back(std::move(reply));
                  }) {
    workers_.SetReplyHandler([this](int slot, uint64_t tag, const std::string& reply) {
      handlers_.OnWorkerReply(slot, tag, reply);
    });
  }

  void Send(const std::string& peer, const MsgpackMap& request) {
    handlers_.Handle(peer, request.Bytes());
  }
  int Pump() { return workers_.Pump(); }
  size_t pending(const std::string& peer) { return replies_[peer].size(); }
  // The oldest reply not yet taken for `peer`, decoded.
  MsgpackValue Take(const std::string& peer) {
    EXPECT_FALSE(replies_[peer].empty()) << "no reply for " << peer;
    handles_.push_back(
        msgpack::unpack(replies_[peer].front().data(), replies_[peer].front().size()));
    replies_[peer].pop_front();
    return MsgpackValue(handles_.back().get(), "reply");
  }
  // Sends, serves it completely and returns the reply.
  MsgpackValue Call(const std::string& peer, const MsgpackMap& request) {
    Send(peer, request);
    Pump();
    return Take(peer);
  }
  int64_t MakeReset(const std::string& peer, int count) {
    const MsgpackValue made = Call(peer, Make(count));
    EXPECT_TRUE(made.Get("ok").Bool());
    const int64_t group = made.Get("group").Integer();
    EXPECT_TRUE(Call(peer, Op("reset", group).AddValue("seed", 1)).Get("ok").Bool());
    return group;
  }
  static MsgpackMap Make(int count) {
    return MsgpackMap()
        .AddValue("op", std::string("make"))
        .AddValue("face", std::string("compensation"))
        .AddValue("count", count)
        .AddMap("config", MsgpackMap().AddValue("world_set", std::string("gen:0:3")));
  }
  static MsgpackMap Op(const char* op, int64_t group) {
    return MsgpackMap().AddValue("op", std::string(op)).AddValue("group", group);
  }
  static MsgpackMap Step(int64_t group, int count) {
    const std::vector<float> zeros(static_cast<size_t>(count) * 2, 0.0f);
    return Op("step", group).Add("action", [zeros, count](MsgpackPacker& p) {
      wire::PackArray(p, DType::kFloat32, {count, 2}, zeros.data(), zeros.size() * 4);
    });
  }
  InProcessWorkers& workers() { return workers_; }
  RequestHandlers& handlers() { return handlers_; }

 private:
  InProcessWorkers workers_;
  RequestHandlers handlers_;
  std::map<std::string, std::deque<std::string>> replies_;
  std::deque<msgpack::object_handle> handles_;
};

std::string Code(const MsgpackValue& reply) {
  return reply.Get("ok").Bool() ? "ok" : reply.Get("error").Get("code").String();
}

TEST(RequestHandlersTest, OtherRequestsAreAnsweredWhileAGroupWaitsOnItsWorkers) {
  Harness h(2);
  const int64_t group = h.MakeReset("a", 4);
  h.Send("a", Harness::Step(group, 4));
  EXPECT_EQ(h.pending("a"), 0u);  // with the workers
  h.Send("b", MsgpackMap().AddValue("op", std::string("ping")));
  EXPECT_EQ(Code(h.Take("b")), "ok");  // answered without the workers
  EXPECT_EQ(h.handlers().requests_in_flight(), 1);
  h.Pump();
  EXPECT_EQ(Code(h.Take("a")), "ok");
}

TEST(RequestHandlersTest, AGroupsRequestsRunInOrderBehindItsRunningOne) {
  Harness h(2);
  const int64_t group = h.MakeReset("a", 2);
  h.Send("a", Harness::Step(group, 2).AddValue("id", 1));
  h.Send("a", Harness::Step(group, 2).AddValue("id", 2));
  h.Send("a", Harness::Op("close", group).AddValue("id", 3));
  h.Send("a", Harness::Step(group, 2).AddValue("id", 4));
  h.Pump();
  std::vector<std::pair<int64_t, std::string>> answers;
  for (int k = 0; k < 4; ++k) {
    const MsgpackValue reply = h.Take("a");
    answers.emplace_back(reply.Get("id").Integer(), Code(reply));
  }
  EXPECT_EQ(answers, (std::vector<std::pair<int64_t, std::string>>{
                         {1, "ok"}, {2, "ok"}, {3, "ok"}, {4, "unknown_group"}}));
}

TEST(RequestHandlersTest, TheQueueBehindAGroupIsBounded) {
  ServerLimits limits;
  limits.max_requests_queued_per_group = 2;
  Harness h(1, limits);
  const int64_t group = h.MakeReset("a", 1);
  for (int k = 0; k < 4; ++k) h.Send("a", Harness::Step(group, 1));
  EXPECT_EQ(Code(h.Take("a")), "limit_exceeded");  // the fourth: one running, two waiting
  h.Pump();
  for (int k = 0; k < 3; ++k) EXPECT_EQ(Code(h.Take("a")), "ok");
}

TEST(RequestHandlersTest, APartFailingWhereOthersSucceededRetiresTheGroup) {
  Harness h(2);
  const int64_t group = h.MakeReset("a", 2);  // one env on each worker
  h.workers().FailNext(1, "internal", "simulated failure");
  const MsgpackValue failed = h.Call("a", Harness::Step(group, 2));
  EXPECT_EQ(Code(failed), "internal");
  EXPECT_NE(failed.Get("error").Get("message").String().find("retired"), std::string::npos);
  EXPECT_EQ(Code(h.Call("a", Harness::Step(group, 2))), "worker_lost");
}

TEST(RequestHandlersTest, AFailureOnEveryPartLeavesTheGroupUsable) {
  Harness h(2);
  const int64_t group = h.MakeReset("a", 2);
  h.workers().FailNext(0, "bad_request", "refused");
  h.workers().FailNext(1, "bad_request", "refused");
  EXPECT_EQ(Code(h.Call("a", Harness::Step(group, 2))), "bad_request");
  EXPECT_EQ(Code(h.Call("a", Harness::Step(group, 2))), "ok");
}

TEST(RequestHandlersTest, AFailedMakeLeavesNoGroupAndNoEnvs) {
  Harness h(2);
  h.workers().FailNext(1, "internal", "simulated failure");
  EXPECT_EQ(Code(h.Call("a", Harness::Make(2))), "internal");
  h.Pump();  // the closes of the part that was made
  EXPECT_EQ(h.workers().host(0).env_count(), 0);
  EXPECT_EQ(h.workers().host(1).env_count(), 0);
  const MsgpackValue stats = h.Call("a", MsgpackMap().AddValue("op", std::string("stats")));
  EXPECT_EQ(stats.Get("groups").Integer(), 0);
}

TEST(RequestHandlersTest, ALostWorkerAnswersItsWaitingRequestsAndRetiresItsGroups) {
  Harness h(2);
  const int64_t group = h.MakeReset("a", 2);
  const int64_t elsewhere = h.MakeReset("b", 1);  // on one worker only
  h.Send("a", Harness::Step(group, 2));
  h.workers().Replace(1);
  h.handlers().WorkerLost(1, "was killed by signal 9");
  EXPECT_EQ(Code(h.Take("a")), "worker_lost");
  h.Pump();  // worker 0's late reply is dropped
  EXPECT_EQ(h.pending("a"), 0u);
  EXPECT_EQ(Code(h.Call("a", Harness::Step(group, 2))), "worker_lost");
  const int64_t on_zero =
      h.Call("b", MsgpackMap().AddValue("op", std::string("stats"))).Get("groups").Integer();
  EXPECT_EQ(on_zero, 2);
  (void)elsewhere;
}

TEST(RequestHandlersTest, StoppingAnswersEveryOpenRequest) {
  Harness h(1);
  const int64_t group = h.MakeReset("a", 1);
  h.Send("a", Harness::Step(group, 1));
  h.Send("a", Harness::Step(group, 1));  // queued behind it
  h.handlers().FailAll("server_stopping", "stopping");
  EXPECT_EQ(Code(h.Take("a")), "server_stopping");
  EXPECT_EQ(Code(h.Take("a")), "server_stopping");
  EXPECT_EQ(h.handlers().requests_in_flight(), 0);
}

TEST(RequestHandlersTest, HandlesAreRandomAndAnotherPeersGuessIsUnknown) {
  Harness h(1);
  const int64_t first = h.MakeReset("a", 1);
  const int64_t second = h.MakeReset("a", 1);
  EXPECT_GT(first, 1 << 20);
  EXPECT_NE(second, first + 1);
  EXPECT_EQ(Code(h.Call("b", Harness::Step(first + 1, 1))), "unknown_group");
}

TEST(RequestHandlersTest, LimitsPerPeerAndInTotal) {
  ServerLimits limits;
  limits.max_envs_per_group = 2;
  limits.max_envs_per_connection = 3;
  limits.max_envs = 4;
  Harness h(1, limits);
  EXPECT_EQ(Code(h.Call("a", Harness::Make(3))), "limit_exceeded");
  EXPECT_EQ(Code(h.Call("a", Harness::Make(2))), "ok");
  EXPECT_EQ(Code(h.Call("a", Harness::Make(2))), "limit_exceeded");  // 4 > 3 for a
  EXPECT_EQ(Code(h.Call("b", Harness::Make(2))), "ok");
  EXPECT_EQ(Code(h.Call("c", Harness::Make(1))), "limit_exceeded");  // 5 > 4 in total
}

TEST(RequestHandlersTest, AnEndedEnvIsRefusedBeforeAnyEnvSteps) {
  Harness h(2);
  const int64_t group = h.MakeReset("a", 2);
  // Compensation episodes are 5 steps: the fifth step ends both.
  for (int k = 0; k < 5; ++k) EXPECT_EQ(Code(h.Call("a", Harness::Step(group, 2))), "ok");
  const MsgpackValue refused = h.Call("a", Harness::Step(group, 2));
  EXPECT_EQ(Code(refused), "bad_request");
  EXPECT_NE(refused.Get("error").Get("message").String().find("env 0's episode has ended"),
            std::string::npos);
  EXPECT_EQ(Code(h.Call("a", Harness::Op("reset", group))), "ok");
  EXPECT_EQ(Code(h.Call("a", Harness::Step(group, 2))), "ok");  // the group is fine
}

TEST(RequestHandlersTest, ClosingALostGroupFreesItsPartsOnTheSurvivingWorkers) {
  Harness h(2);
  const int64_t group = h.MakeReset("a", 2);
  EXPECT_EQ(h.workers().host(0).env_count(), 1);
  h.workers().Replace(1);
  h.handlers().WorkerLost(1, "was killed by signal 9");
  EXPECT_EQ(Code(h.Call("a", Harness::Op("close", group))), "ok");
  h.Pump();
  EXPECT_EQ(h.workers().host(0).env_count(), 0);
}

TEST(RequestHandlersTest, RequestsWaitingBehindAGroupAreBoundedInBytes) {
  ServerLimits limits;
  limits.max_queued_bytes_per_peer = 100;  // one queued step of one env is about 60 bytes
  Harness h(1, limits);
  const int64_t group = h.MakeReset("a", 1);
  for (int k = 0; k < 3; ++k) h.Send("a", Harness::Step(group, 1));
  EXPECT_EQ(Code(h.Take("a")), "limit_exceeded");  // the third would pass 100 bytes
  h.Pump();
  EXPECT_EQ(Code(h.Take("a")), "ok");
  EXPECT_EQ(Code(h.Take("a")), "ok");
}

}  // namespace
}  // namespace barn
