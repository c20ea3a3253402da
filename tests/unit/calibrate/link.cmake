# tests/unit/calibrate: the DEM forward model runs campaigns on worker threads.
find_package(Threads REQUIRED)
target_link_libraries(${_exe} PRIVATE Threads::Threads)
