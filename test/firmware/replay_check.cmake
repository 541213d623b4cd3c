# One replay comparison: the host plays RECORD with CA_METHOD forced to METHOD, then either the
# firmware IMAGE under QEMU or the OTHER host build plays it too; every rotor command within TOL.
if(DEFINED IMAGE)
  set(host_out ${WORK}/host_for_qemu_${METHOD}.out)
else()
  set(host_out ${WORK}/host_for_fma_${METHOD}.out)
endif()
execute_process(COMMAND ${HOST} play ${RECORD} ${host_out} ${METHOD} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "host replay failed")
endif()
if(DEFINED IMAGE)
  set(other_out ${WORK}/qemu_${METHOD}.out)
  execute_process(COMMAND ${QEMU} -M mps2-an386 -nographic -monitor none -serial none -icount shift=0
                          -semihosting-config "enable=on,target=native,arg=replay ${RECORD} ${other_out} ${METHOD}"
                          -kernel ${IMAGE}
                  RESULT_VARIABLE rc TIMEOUT 100)
else()
  set(other_out ${WORK}/fma_${METHOD}.out)
  execute_process(COMMAND ${OTHER} play ${RECORD} ${other_out} ${METHOD} RESULT_VARIABLE rc)
endif()
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "replay failed (exit ${rc})")
endif()
execute_process(COMMAND ${HOST} compare ${host_out} ${other_out} ${TOL} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the replays disagree")
endif()
