list(APPEND STRATA_SIM_BMI055_SOURCES
  src/bmi055/bmi055_emulator.cpp)
