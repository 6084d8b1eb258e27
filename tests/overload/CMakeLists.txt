# Overload and limits (issue 7): a flood of sensor input into the physical workspace through the
# public agent API (also "threaded": one case runs CRANIUM on a worker thread), and floor plans
# too large for the machine. Label "overload".
cera_add_gtest(NAME overload_test
  SOURCES flood_test.cpp map_limits_test.cpp
  LIBS cera robots
  LABELS overload threaded)
