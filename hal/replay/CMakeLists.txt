# oa_hal_replay: the replay "board". A log reader and a virtual clock that hands each
# record, in timestamp order, to a sink (the oneaxis tool binds the sink to oa_app's
# interrupt entry points and main loop). Host only; knows no algorithm.
add_library(oa_hal_replay STATIC oa_replay_log.c oa_replay.c)
target_include_directories(oa_hal_replay PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(oa_hal_replay PRIVATE -Wall -Wextra -Wconversion -Wshadow -Wstrict-prototypes
  -Wmissing-prototypes -Werror)
