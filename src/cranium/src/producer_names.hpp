#pragma once
// The names items carry as their producer (a processor, an outside source, "link:<workspace>"),
// kept for the life of the process. An item can outlive its workspace and whatever made it (a
// reader may hold it; the item pool keeps its memory until then), so the name cannot belong to
// the processor or the workspace. There are few names (one per processor, source and link, the
// same ones again in every episode of a process) and each is kept once.
#include <string_view>

namespace cranium::detail {

// Thread-safe; equal names give the same view, valid until the process ends.
std::string_view producer_name(std::string_view name);

}  // namespace cranium::detail
