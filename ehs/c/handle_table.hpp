#pragma once
/// \file The handles of the C API (ehs_controller*, ehs_plant*, ...) and of the FMUs
/// (fmi2Component, fmi2FMUstate): values of a process-wide table of the live objects and
/// their kinds, not addresses.
///
/// A handle is a slot index, the slot's generation and the object's kind packed into one
/// pointer-sized integer. Every entry point looks its handle up here before it touches an
/// object, so NULL, a freed handle, a handle freed twice, a handle of another kind (a plant
/// passed as a controller) and any value the table never gave out are refused, and each of
/// these checks is defined behaviour: the lookup reads only the table, whose slots are never
/// freed, never the memory the value might point to.
///
/// The lookup is lock-free and allocates nothing (a real-time loop calls it at every sample):
/// an acquire load of the slot's chunk and of the slot's handle. Registering and releasing
/// take one process-wide mutex. A freed slot goes to the back of a FIFO, so that a slot comes
/// back only after every other free one and its old handles stay refused until its generation
/// wraps (2^36 reuses of one slot with 64-bit handles, 2^12 with 32-bit ones).
///
/// What stays undefined: a handle used by one thread while another frees it (the lookup may
/// succeed just before the free, and the call then uses an object being deleted).

#include <atomic>
#include <cstddef>
#include <cstdint>

namespace ehs::c {

enum class HandleKind : std::uint8_t {
  error = 1,
  controller = 2,
  plant = 3,
  trajectory = 4,
  fmu_instance = 5,
  fmu_state = 6,
};

/// The C type of a kind's handles: "ehs_controller", "fmi2Component", ...
[[nodiscard]] const char* handle_type_name(HandleKind kind) noexcept;

using Handle = std::uintptr_t;

namespace handle_detail {

inline constexpr unsigned kKindBits = 4;
inline constexpr unsigned kIndexBits = sizeof(Handle) >= 8 ? 24 : 16;
inline constexpr unsigned kChunkBits = 10;  // 1024 slots a chunk
inline constexpr unsigned kGenerationBits = 8 * sizeof(Handle) - kKindBits - kIndexBits;
inline constexpr std::size_t kChunkSize = std::size_t{1} << kChunkBits;
inline constexpr std::size_t kChunks = std::size_t{1} << (kIndexBits - kChunkBits);
inline constexpr Handle kKindMask = (Handle{1} << kKindBits) - 1;
inline constexpr Handle kIndexMask = (Handle{1} << kIndexBits) - 1;

struct Slot {
  /// The slot's live handle; 0 while the slot is free.
  std::atomic<Handle> handle{0};
  /// The object's address, bit-inverted: so the table does not keep an object that a user
  /// never freed reachable in LeakSanitizer's eyes (a forgotten handle is still reported).
  std::atomic<std::uintptr_t> object{0};
  // Guarded by the table's mutex:
  Handle generation = 0;       ///< of the slot's last handle
  std::uint32_t next_free = 0;  ///< the FIFO of free slots (index + 1; 0: none)
};

/// The chunks of slots, allocated on first use and never freed.
extern std::atomic<Slot*> g_chunks[kChunks];

[[nodiscard]] inline Slot* slot_of(Handle h) noexcept {
  const std::size_t index = (h >> kKindBits) & kIndexMask;
  Slot* chunk = g_chunks[index >> kChunkBits].load(std::memory_order_acquire);
  return chunk != nullptr ? &chunk[index & (kChunkSize - 1)] : nullptr;
}

}  // namespace handle_detail

/// The object of handle `h` when `h` is a live handle of kind `kind`; else nullptr.
/// Lock-free, allocation-free, never reads through `h`.
[[nodiscard]] inline void* find_handle(Handle h, HandleKind kind) noexcept {
  using namespace handle_detail;
  if ((h & kKindMask) != static_cast<Handle>(kind)) return nullptr;
  const Slot* s = slot_of(h);
  if (s == nullptr || s->handle.load(std::memory_order_acquire) != h) return nullptr;
  return reinterpret_cast<void*>(~s->object.load(std::memory_order_relaxed));
}

/// The C type of `h` ("ehs_plant") when it is a live handle of any kind; else nullptr. For the
/// message of a refused handle: one of another kind, or none live.
[[nodiscard]] const char* live_handle_type(Handle h) noexcept;

/// A new handle of kind `kind` for `object`; 0 when every slot is taken or no memory is left.
[[nodiscard]] Handle register_handle(void* object, HandleKind kind) noexcept;

/// Unregisters `h` when it is a live handle of kind `kind` and returns its object, which the
/// caller then deletes; else nullptr (nothing changed).
[[nodiscard]] void* release_handle(Handle h, HandleKind kind) noexcept;

/// How many handles are live (for tests).
[[nodiscard]] std::size_t live_handles() noexcept;

}  // namespace ehs::c
