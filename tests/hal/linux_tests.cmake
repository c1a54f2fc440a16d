# Linux backend tests. They need a real kernel (ptys, ioctls), so none is PORTABLE.
strata_add_test(hal_linux_serial_test SOURCES linux_serial_test.cpp DEPS strata::hal)
strata_add_test(hal_linux_open_failure_test SOURCES linux_open_failure_test.cpp DEPS strata::hal)
# Device-free logic of the Linux backend: CAN frame/filter encoding, V4L2 frame packing, kernel time
# conversion and the ppoll() wait.
strata_add_test(hal_linux_logic_test
  SOURCES linux_can_codec_test.cpp linux_frame_copy_test.cpp linux_kernel_time_test.cpp
  DEPS strata::hal)
strata_add_test(hal_linux_enumerate_test SOURCES linux_enumerate_test.cpp DEPS strata::hal)
