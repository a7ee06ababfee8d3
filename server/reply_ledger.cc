#include "server/reply_ledger.h"

namespace barn {

ReplyLedger::ReplyLedger() : books_(std::make_shared<Books>()) {}

zmq::message_t ReplyLedger::Message(const std::string& peer, std::string reply) {
  auto* held = new Held{books_, peer, std::move(reply)};
  {
    std::lock_guard<std::mutex> lock(books_->mutex);
    books_->queued[peer] += held->bytes.size();
    books_->total += held->bytes.size();
  }
  return zmq::message_t(held->bytes.data(), held->bytes.size(), &ReplyLedger::Free, held);
}

void ReplyLedger::Free(void*, void* hint) {
  auto* held = static_cast<Held*>(hint);
  {
    std::lock_guard<std::mutex> lock(held->books->mutex);
    auto it = held->books->queued.find(held->peer);
    it->second -= held->bytes.size();
    if (it->second == 0) held->books->queued.erase(it);
    held->books->total -= held->bytes.size();
  }
  delete held;
}

size_t ReplyLedger::queued(const std::string& peer) const {
  std::lock_guard<std::mutex> lock(books_->mutex);
  auto it = books_->queued.find(peer);
  return it == books_->queued.end() ? 0 : it->second;
}

size_t ReplyLedger::total() const {
  std::lock_guard<std::mutex> lock(books_->mutex);
  return books_->total;
}

}  // namespace barn
