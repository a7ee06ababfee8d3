#include "server/env_host.h"

#include <gtest/gtest.h>

namespace barn {
namespace {

// A worker request {"op": op, "group": group, ...} as the supervisor sends it.
MsgpackMap WorkerRequest(const char* op, int64_t group) {
  MsgpackMap request;
  request.AddValue("op", std::string(op)).AddValue("group", group);
  return request;
}

MsgpackValue Decode(const std::string& bytes, msgpack::object_handle* handle) {
  *handle = msgpack::unpack(bytes.data(), bytes.size());
  return MsgpackValue(handle->get(), "reply");
}

TEST(EnvHostTest, MakeResetStepInProcess) {
  EnvHost host;
  msgpack::object_handle handle;
  const std::string make =
      WorkerRequest("make", 1)
          .AddValue("face", std::string("compensation"))
          .AddMap("config", MsgpackMap().AddValue("world_set", std::string("gen:0:2")))
          .AddValue("seeds", std::vector<int>{1, 2})
          .Bytes();
  EXPECT_TRUE(Decode(host.Handle(make), &handle).Get("ok").Bool());
  EXPECT_EQ(host.env_count(), 2);
  const std::string reset =
      WorkerRequest("reset", 1).AddValue("envs", std::vector<int>{0, 1}).Bytes();
  const MsgpackValue reply = Decode(host.Handle(reset), &handle);
  ASSERT_TRUE(reply.Get("ok").Bool());
  const wire::Array waypoints = wire::ReadArray(reply.Get("obs").Get("obs:waypoints"));
  EXPECT_EQ(waypoints.shape, (std::vector<int64_t>{2, 5, 3}));
  EXPECT_EQ(reply.Get("info").Get("info:world").StringList().size(), 2u);
  const float zeros[4] = {0, 0, 0, 0};
  const std::string step =
      WorkerRequest("step", 1)
          .Add("action",
               [&](wire::Packer& p) {
                 wire::PackArray(p, DType::kFloat32, {2, 2}, zeros, sizeof(zeros));
               })
          .Bytes();
  const MsgpackValue stepped = Decode(host.Handle(step), &handle);
  ASSERT_TRUE(stepped.Get("ok").Bool());
  EXPECT_EQ(wire::ReadArray(stepped.Get("reward")).shape, (std::vector<int64_t>{2}));

  const std::string render =
      WorkerRequest("render", 1).AddValue("envs", std::vector<int>{1}).Bytes();
  const MsgpackValue rendered = Decode(host.Handle(render), &handle);
  ASSERT_TRUE(rendered.Get("ok").Bool());
  const wire::Array frames = wire::ReadArray(rendered.Get("frames"));
  EXPECT_EQ(frames.dtype, DType::kUInt8);
  EXPECT_EQ(frames.shape, (std::vector<int64_t>{1, 600, 260, 3}));
}

TEST(EnvHostTest, FailuresBecomeErrorReplies) {
  EnvHost host;
  msgpack::object_handle handle;
  EXPECT_EQ(Decode(host.Handle("\xc1"), &handle).Get("error").Get("code").String(), "bad_message");
  const std::string unknown = WorkerRequest("step", 4).Bytes();
  EXPECT_EQ(Decode(host.Handle(unknown), &handle).Get("error").Get("code").String(),
            "unknown_group");
  const std::string bad_config = WorkerRequest("make", 1)
                                     .AddValue("face", std::string("tuning"))
                                     .AddMap("config", MsgpackMap().AddDouble("laser_clip", -1.0))
                                     .Add("seeds",
                                          [](wire::Packer& p) {
                                            p.pack_array(1);
                                            p.pack_nil();
                                          })
                                     .Bytes();
  const MsgpackValue reply = Decode(host.Handle(bad_config), &handle);
  EXPECT_EQ(reply.Get("error").Get("code").String(), "bad_config");
  EXPECT_NE(reply.Get("error").Get("message").String().find("laser_clip"), std::string::npos);
}

}  // namespace
}  // namespace barn
