list(APPEND STRATA_DRIVERS_BMI055_SOURCES
  src/bmi055/driver.cpp
  src/bmi055/fifo_decode.cpp
  src/bmi055/register_table.cpp)
