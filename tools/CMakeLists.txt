# Host-only tools: the `oneaxis` command and its helpers (may use float and libc).
add_subdirectory(oneaxis)
