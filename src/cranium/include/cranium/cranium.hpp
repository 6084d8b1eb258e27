#pragma once
// CRANIUM: workspaces where specialized processors compete and collaborate over content
// items, modulated by context commands. Knows nothing of robots, MuJoCo or CERA.
#include "cranium/clock.hpp"
#include "cranium/context_index.hpp"
#include "cranium/executor.hpp"
#include "cranium/item.hpp"
#include "cranium/json_writer.hpp"
#include "cranium/random.hpp"
#include "cranium/processor.hpp"
#include "cranium/trace.hpp"
#include "cranium/trace_queue.hpp"
#include "cranium/workspace.hpp"
