#include "server/env_host.h"

#include <gtest/gtest.h>

namespace barn {
namespace {

std::string Request(const std::function<void(wire::Packer&)>& write) {
  msgpack::sbuffer buffer;
  wire::Packer p(buffer);
  write(p);
  return std::string(buffer.data(), buffer.size());
}

MsgpackValue Decode(const std::string& bytes, msgpack::object_handle* handle) {
  *handle = msgpack::unpack(bytes.data(), bytes.size());
  return MsgpackValue(handle->get(), "reply");
}

TEST(EnvHostTest, MakeResetStepInProcess) {
  EnvHost host;
  msgpack::object_handle handle;
  auto make = Request([](wire::Packer& p) {
    p.pack_map(5);
    p.pack("op");
    p.pack("make");
    p.pack("group");
    p.pack(1);
    p.pack("face");
    p.pack("compensation");
    p.pack("config");
    p.pack_map(1);
    p.pack("world_set");
    p.pack("gen:0:2");
    p.pack("seeds");
    p.pack(std::vector<int>{1, 2});
  });
  EXPECT_TRUE(Decode(host.Handle(make), &handle).Get("ok").Bool());
  EXPECT_EQ(host.env_count(), 2);
  auto reset = Request([](wire::Packer& p) {
    p.pack_map(3);
    p.pack("op");
    p.pack("reset");
    p.pack("group");
    p.pack(1);
    p.pack("envs");
    p.pack(std::vector<int>{0, 1});
  });
  const MsgpackValue reply = Decode(host.Handle(reset), &handle);
  ASSERT_TRUE(reply.Get("ok").Bool());
  const wire::Array waypoints = wire::ReadArray(reply.Get("obs").Get("obs:waypoints"));
  EXPECT_EQ(waypoints.shape, (std::vector<int64_t>{2, 5, 3}));
  EXPECT_EQ(reply.Get("info").Get("info:world").StringList().size(), 2u);
  const float zeros[4] = {0, 0, 0, 0};
  auto step = Request([&](wire::Packer& p) {
    p.pack_map(3);
    p.pack("op");
    p.pack("step");
    p.pack("group");
    p.pack(1);
    p.pack("action");
    wire::PackArray(p, DType::kFloat32, {2, 2}, zeros, sizeof(zeros));
  });
  const MsgpackValue stepped = Decode(host.Handle(step), &handle);
  ASSERT_TRUE(stepped.Get("ok").Bool());
  EXPECT_EQ(wire::ReadArray(stepped.Get("reward")).shape, (std::vector<int64_t>{2}));

  auto render = Request([](wire::Packer& p) {
    p.pack_map(3);
    p.pack("op");
    p.pack("render");
    p.pack("group");
    p.pack(1);
    p.pack("envs");
    p.pack(std::vector<int>{1});
  });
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
  auto unknown = Request([](wire::Packer& p) {
    p.pack_map(2);
    p.pack("op");
    p.pack("step");
    p.pack("group");
    p.pack(4);
  });
  EXPECT_EQ(Decode(host.Handle(unknown), &handle).Get("error").Get("code").String(),
            "unknown_group");
  auto bad_config = Request([](wire::Packer& p) {
    p.pack_map(5);
    p.pack("op");
    p.pack("make");
    p.pack("group");
    p.pack(1);
    p.pack("face");
    p.pack("tuning");
    p.pack("config");
    p.pack_map(1);
    p.pack("laser_clip");
    p.pack(-1.0);
    p.pack("seeds");
    p.pack_array(1);
    p.pack_nil();
  });
  const MsgpackValue reply = Decode(host.Handle(bad_config), &handle);
  EXPECT_EQ(reply.Get("error").Get("code").String(), "bad_config");
  EXPECT_NE(reply.Get("error").Get("message").String().find("laser_clip"), std::string::npos);
}

}  // namespace
}  // namespace barn
