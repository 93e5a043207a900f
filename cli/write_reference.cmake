# cmake -DEXE=<blocksim> -DFORMAT=<man|bash> -DOUT=<file> -P write_reference.cmake
# Writes `blocksim help --format FORMAT` to OUT, through a temporary file: OUT is the whole
# output or is not there.
execute_process(COMMAND "${EXE}" help --format "${FORMAT}"
  OUTPUT_FILE "${OUT}.part" RESULT_VARIABLE status ERROR_VARIABLE err)
if(NOT status EQUAL 0)
  file(REMOVE "${OUT}.part")
  message(FATAL_ERROR "${EXE} help --format ${FORMAT} failed (${status}): ${err}")
endif()
file(RENAME "${OUT}.part" "${OUT}")
