#pragma once
// Which writer speaks for each agent id on one `own` topic (a topic keyed by the writing
// agent), so that two writers claiming one id are noticed: a second robot configured with the
// same id, or a participant that publishes under another robot's id. Without DDS Security
// nothing stops it from being heard; this makes it seen and reported.
//
// Rules: the first writer heard for an id holds it. A sample of that id from another writer
// is a conflict if the holder is still matched (still on the network), and a take-over (a
// robot that restarted: new participant, new writer) if it is not. The agent's own id is held
// by its own writer from the start, so any other writer of it is a conflict. Each conflicting
// writer is counted once. Fixed capacity; ids beyond it are not tracked (counted).
#include <array>
#include <cstddef>
#include <cstdint>

namespace dfcov::dds::detail {

inline constexpr std::size_t kMaxClaimedIds = 64;

struct ClaimVerdict {
  bool new_conflict = false;  // a writer not seen before claims an id another writer holds
};

class WriterClaims {
 public:
  using Handle = std::uint64_t;  // dds_instance_handle_t of the writer (publication handle)

  void clear() {
    size_ = 0;
    untracked_ = 0;
  }

  // The agent's own id, held by its own writer for good.
  void hold_own(std::uint32_t id, Handle own_writer) {
    Entry* e = find_or_add(id);
    if (e == nullptr) return;
    e->holder = own_writer;
    e->own = true;
  }

  // `still_matched(holder)` asks the middleware whether the holder is still on the network; it
  // is called only when a different writer speaks for a held id.
  template <typename StillMatched>
  ClaimVerdict offer(std::uint32_t id, Handle writer, StillMatched&& still_matched) {
    ClaimVerdict v;
    Entry* e = find_or_add(id);
    if (e == nullptr) {
      ++untracked_;
      return v;
    }
    if (e->holder == 0) {
      e->holder = writer;
      return v;
    }
    if (writer == e->holder || writer == e->rival) return v;
    if (!e->own && !still_matched(e->holder)) {
      e->holder = writer;  // the previous writer has left: a restart, not a conflict
      e->rival = 0;
      return v;
    }
    e->rival = writer;
    v.new_conflict = true;
    return v;
  }

  std::uint64_t untracked() const { return untracked_; }

 private:
  struct Entry {
    std::uint32_t id = 0;
    Handle holder = 0;
    Handle rival = 0;  // the last writer found in conflict with the holder
    bool own = false;
  };

  Entry* find_or_add(std::uint32_t id) {
    for (std::size_t i = 0; i < size_; ++i) {
      if (entries_[i].id == id) return &entries_[i];
    }
    if (size_ == entries_.size()) return nullptr;
    entries_[size_] = Entry{};
    entries_[size_].id = id;
    return &entries_[size_++];
  }

  std::array<Entry, kMaxClaimedIds> entries_{};
  std::size_t size_ = 0;
  std::uint64_t untracked_ = 0;
};

}  // namespace dfcov::dds::detail
