#include "server/job_table.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace barn {
namespace {

Job WaitingOn(std::set<int> slots, const std::string& op = "step") {
  Job job;
  job.op = op;
  job.waiting = std::move(slots);
  return job;
}

TEST(JobTableTest, AJobIsCompleteWhenItsLastWorkerAnswers) {
  JobTable jobs;
  const uint64_t tag = jobs.Add(WaitingOn({0, 2}));
  EXPECT_FALSE(jobs.Answer(tag, 2, "two"));
  EXPECT_TRUE(jobs.Answer(tag, 0, "zero"));
  const Job job = jobs.Take(tag);
  EXPECT_EQ(job.replies, (std::map<int, std::string>{{0, "zero"}, {2, "two"}}));
  EXPECT_TRUE(job.waiting.empty());
  EXPECT_EQ(jobs.size(), 0);
}

TEST(JobTableTest, RepliesOfGoneJobsAndOfSlotsNotAskedAreIgnored) {
  JobTable jobs;
  const uint64_t tag = jobs.Add(WaitingOn({1}));
  EXPECT_FALSE(jobs.Answer(tag, 0, "not asked"));
  EXPECT_FALSE(jobs.Answer(tag + 1, 1, "no such job"));
  EXPECT_TRUE(jobs.Answer(tag, 1, "asked"));
  EXPECT_FALSE(jobs.Answer(tag, 1, "twice"));  // already answered
  EXPECT_EQ(jobs.Take(tag).replies.at(1), "asked");
  EXPECT_FALSE(jobs.Answer(tag, 1, "late"));
  EXPECT_THROW(jobs.Take(tag), std::out_of_range);
}

TEST(JobTableTest, TagsAreNeverReusedAndNameTheJobsWaitingOnASlot) {
  JobTable jobs;
  const uint64_t a = jobs.Add(WaitingOn({0, 1}));
  const uint64_t b = jobs.Add(WaitingOn({1}));
  jobs.Take(b);
  const uint64_t c = jobs.Add(WaitingOn({0}));
  EXPECT_LT(a, b);
  EXPECT_LT(b, c);
  EXPECT_EQ(jobs.WaitingOn(0), (std::vector<uint64_t>{a, c}));
  EXPECT_EQ(jobs.WaitingOn(1), (std::vector<uint64_t>{a}));
  EXPECT_EQ(jobs.tags(), (std::vector<uint64_t>{a, c}));
  EXPECT_TRUE(jobs.contains(c));
  EXPECT_FALSE(jobs.contains(b));
}

}  // namespace
}  // namespace barn
