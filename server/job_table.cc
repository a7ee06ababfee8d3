#include "server/job_table.h"

#include <stdexcept>

namespace barn {

uint64_t JobTable::Add(Job job) {
  const uint64_t tag = next_tag_++;
  jobs_.emplace(tag, std::move(job));
  return tag;
}

bool JobTable::Answer(uint64_t tag, int slot, std::string reply) {
  auto it = jobs_.find(tag);
  if (it == jobs_.end() || !it->second.waiting.count(slot)) return false;
  it->second.waiting.erase(slot);
  it->second.replies[slot] = std::move(reply);
  return it->second.waiting.empty();
}

Job JobTable::Take(uint64_t tag) {
  auto it = jobs_.find(tag);
  if (it == jobs_.end()) throw std::out_of_range("no job with tag " + std::to_string(tag));
  Job job = std::move(it->second);
  jobs_.erase(it);
  return job;
}

std::vector<uint64_t> JobTable::WaitingOn(int slot) const {
  std::vector<uint64_t> tags;
  for (const auto& [tag, job] : jobs_) {
    if (job.waiting.count(slot)) tags.push_back(tag);
  }
  return tags;
}

std::vector<uint64_t> JobTable::tags() const {
  std::vector<uint64_t> all;
  for (const auto& [tag, job] : jobs_) all.push_back(tag);
  return all;
}

}  // namespace barn
