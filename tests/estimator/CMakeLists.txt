foreach(part math ins filters fusion geo eval mavlink mapfusion slam2d stereo survey)
  include(${part}_tests.cmake)
endforeach()
