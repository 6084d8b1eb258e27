# experiments: scenario files, the episode runner, metrics and outputs (library `experiments`),
# and the `cera` command (target cera_cli: the name `cera` is the CERA library's).
find_package(tinyxml2 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

# every source but the program's main (new files join without editing this list)
file(GLOB experiments_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM experiments_sources ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cpp)
# the report pages (report/*.html, *.css, *.js), compiled in as strings (report_assets.hpp)
set(report_assets
  kEpisodePageHtml=${CMAKE_CURRENT_SOURCE_DIR}/report/episode.html
  kEpisodePageScript=${CMAKE_CURRENT_SOURCE_DIR}/report/episode.js
  kSweepPageHtml=${CMAKE_CURRENT_SOURCE_DIR}/report/sweep.html
  kSweepPageScript=${CMAKE_CURRENT_SOURCE_DIR}/report/sweep.js
  kReportStyle=${CMAKE_CURRENT_SOURCE_DIR}/report/report.css
  kReportCommonScript=${CMAKE_CURRENT_SOURCE_DIR}/report/common.js)
set(report_asset_files ${report_assets})
list(TRANSFORM report_asset_files REPLACE "^[^=]*=" "")
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp -DNAMESPACE=experiments::detail
          "-DFILES=${report_assets}" -P ${CERA_SOURCE_DIR}/cmake/EmbedFiles.cmake
  DEPENDS ${report_asset_files} ${CERA_SOURCE_DIR}/cmake/EmbedFiles.cmake
  COMMENT "Embedding the report pages"
  VERBATIM)
list(APPEND experiments_sources ${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp)
# on its own: an edit of a page recompiles that file alone
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/report_assets.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)

add_library(experiments ${experiments_sources})
target_include_directories(experiments
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(experiments
  PUBLIC cera robots cranium tracing
  PRIVATE render mcap_writer tinyxml2::tinyxml2 nlohmann_json::nlohmann_json)
# episodes record through render's video module, which render loads at run time: build it too
add_dependencies(experiments render_video_module)
# the built-in scenarios (scenarios/default.xml is what `cera run` runs without a file)
target_compile_definitions(experiments PRIVATE CERA_SCENARIOS_DIR="${CERA_SOURCE_DIR}/scenarios")

add_executable(cera_cli src/main.cpp)
target_link_libraries(cera_cli PRIVATE experiments)
set_target_properties(cera_cli PROPERTIES OUTPUT_NAME cera)
