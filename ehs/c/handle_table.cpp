// The table of live handles (handle_table.hpp).
#include "ehs/c/handle_table.hpp"

#include <mutex>
#include <new>

namespace ehs::c {

namespace handle_detail {
constinit std::atomic<Slot*> g_chunks[kChunks]{};
}  // namespace handle_detail

namespace {

using namespace handle_detail;

// Registering and releasing: the free slots' FIFO, and the count of slots ever used.
constinit std::mutex g_mutex;
constinit std::uint32_t g_free_head = 0;  // index + 1 of the oldest free slot; 0: none
constinit std::uint32_t g_free_tail = 0;  // index + 1 of the newest
constinit std::size_t g_used = 0;         // slots [0, g_used) have been handed out at least once
constinit std::size_t g_live = 0;

Slot& slot_at(std::size_t index) noexcept {
  return g_chunks[index >> kChunkBits].load(std::memory_order_relaxed)[index & (kChunkSize - 1)];
}

// Frees the chunks when the library is unloaded (an FMU's binary at dlclose) or the process
// exits: the table, not its users, owns them. A lookup after that finds no chunk and refuses.
struct ChunkOwner {
  ChunkOwner() = default;
  ChunkOwner(const ChunkOwner&) = delete;
  ChunkOwner& operator=(const ChunkOwner&) = delete;
  ~ChunkOwner() {
    const std::lock_guard<std::mutex> lock(g_mutex);
    for (std::atomic<Slot*>& chunk : g_chunks) delete[] chunk.exchange(nullptr, std::memory_order_acq_rel);
    g_free_head = g_free_tail = 0;
    g_used = 0;
    g_live = 0;
  }
};
constinit ChunkOwner g_chunk_owner;

Handle make_handle(Handle generation, std::size_t index, HandleKind kind) noexcept {
  return (generation << (kKindBits + kIndexBits)) | (static_cast<Handle>(index) << kKindBits) |
         static_cast<Handle>(kind);
}

}  // namespace

const char* handle_type_name(HandleKind kind) noexcept {
  switch (kind) {
    case HandleKind::error: return "ehs_error";
    case HandleKind::controller: return "ehs_controller";
    case HandleKind::plant: return "ehs_plant";
    case HandleKind::trajectory: return "ehs_trajectory";
    case HandleKind::fmu_instance: return "fmi2Component";
    case HandleKind::fmu_state: return "fmi2FMUstate";
  }
  return "handle";
}

const char* live_handle_type(Handle h) noexcept {
  const unsigned kind = static_cast<unsigned>(h & kKindMask);
  if (kind < static_cast<unsigned>(HandleKind::error) || kind > static_cast<unsigned>(HandleKind::fmu_state)) {
    return nullptr;
  }
  const Slot* s = slot_of(h);
  if (s == nullptr || s->handle.load(std::memory_order_acquire) != h) return nullptr;
  return handle_type_name(static_cast<HandleKind>(kind));
}

Handle register_handle(void* object, HandleKind kind) noexcept {
  const std::lock_guard<std::mutex> lock(g_mutex);
  std::size_t index = 0;
  if (g_free_head != 0) {
    index = g_free_head - 1;
    g_free_head = slot_at(index).next_free;
    if (g_free_head == 0) g_free_tail = 0;
  } else {
    if (g_used == kChunks * kChunkSize) return 0;
    index = g_used;
    std::atomic<Slot*>& chunk = g_chunks[index >> kChunkBits];
    if (chunk.load(std::memory_order_relaxed) == nullptr) {
      Slot* fresh = new (std::nothrow) Slot[kChunkSize];
      if (fresh == nullptr) return 0;
      chunk.store(fresh, std::memory_order_release);
    }
    ++g_used;
  }
  Slot& s = slot_at(index);
  s.next_free = 0;
  // The next generation, skipping 0 so that no handle is 0 (NULL).
  s.generation = (s.generation + 1) & ((Handle{1} << kGenerationBits) - 1);
  if (s.generation == 0) s.generation = 1;
  const Handle h = make_handle(s.generation, index, kind);
  s.object.store(~reinterpret_cast<std::uintptr_t>(object), std::memory_order_relaxed);
  s.handle.store(h, std::memory_order_release);  // publishes the object with the handle
  ++g_live;
  return h;
}

void* release_handle(Handle h, HandleKind kind) noexcept {
  const std::lock_guard<std::mutex> lock(g_mutex);
  if ((h & kKindMask) != static_cast<Handle>(kind)) return nullptr;
  Slot* s = slot_of(h);
  if (s == nullptr || s->handle.load(std::memory_order_relaxed) != h) return nullptr;
  s->handle.store(0, std::memory_order_release);
  void* object = reinterpret_cast<void*>(~s->object.load(std::memory_order_relaxed));
  s->object.store(0, std::memory_order_relaxed);
  const auto index = static_cast<std::uint32_t>((h >> kKindBits) & kIndexMask);
  s->next_free = 0;
  if (g_free_tail != 0) {
    slot_at(g_free_tail - 1).next_free = index + 1;
  } else {
    g_free_head = index + 1;
  }
  g_free_tail = index + 1;
  --g_live;
  return object;
}

std::size_t live_handles() noexcept {
  const std::lock_guard<std::mutex> lock(g_mutex);
  return g_live;
}

}  // namespace ehs::c
