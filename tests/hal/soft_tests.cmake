strata_add_test(hal_soft_serial_test SOURCES soft_serial_port_test.cpp DEPS strata::hal PORTABLE)
strata_add_test(hal_soft_devices_test
  SOURCES soft_bus_device_test.cpp soft_gpio_line_test.cpp soft_can_bus_test.cpp soft_usb_hid_test.cpp
          soft_video_source_test.cpp
  DEPS strata::hal PORTABLE)
# The device log: replay queue, recording taps and replay devices.
strata_add_test(hal_io_log_test SOURCES io_log_test.cpp DEPS strata::hal PORTABLE)
