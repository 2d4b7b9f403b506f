#pragma once
// Which agent id each remote writer of an agent-keyed topic may speak for, learned from the
// partition of its publisher (partitions.hpp) the first time one of its samples arrives, and
// kept per publication handle so the middleware is asked once per writer, not per sample.
// I/O thread only. Fixed capacity: when full the oldest entry is forgotten (and looked up
// again if that writer speaks again).
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace dfcov::dds::detail {

inline constexpr std::size_t kCachedWriters = 64;

class WriterPartitions {
 public:
  using Handle = std::uint64_t;  // dds_instance_handle_t of the writer (publication handle)
  // What a writer's partition says: the id it binds, or nothing when it binds none (another
  // partition, several); `known` false when the reader does not know the writer (any more).
  struct Binding {
    bool known = false;
    std::optional<std::uint16_t> id;
  };

  void clear() {
    size_ = 0;
    next_ = 0;
    lookups_ = 0;
  }

  // `look_up(writer)` asks the middleware; called only for a writer not cached.
  template <typename LookUp>
  Binding binding_of(Handle writer, LookUp&& look_up) {
    for (std::size_t i = 0; i < size_; ++i) {
      if (entries_[i].writer == writer) return entries_[i].binding;
    }
    ++lookups_;
    const Binding b = look_up(writer);
    // A writer the reader does not know is not cached: it may be known on the next sample.
    if (!b.known) return b;
    Entry& e = size_ < entries_.size() ? entries_[size_++] : entries_[next_++ % entries_.size()];
    e = Entry{writer, b};
    return b;
  }

  std::uint64_t lookups() const { return lookups_; }

 private:
  struct Entry {
    Handle writer = 0;
    Binding binding;
  };
  std::array<Entry, kCachedWriters> entries_{};
  std::size_t size_ = 0;
  std::size_t next_ = 0;
  std::uint64_t lookups_ = 0;
};

// The binding of `writer`'s partition as `reader` sees it. Allocates (Cyclone copies the QoS):
// I/O thread only.
WriterPartitions::Binding look_up_writer_partition(std::int32_t reader, std::uint64_t writer);

}  // namespace dfcov::dds::detail
