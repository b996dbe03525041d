# One binary per stage: build/bin/bonnet-<stage>. Stages not implemented yet are absent.
function(bonnet_stage name)
  add_executable(bonnet-${name} ${name}/main.cpp)
  target_link_libraries(bonnet-${name} PRIVATE bonnet_common)
endfunction()

bonnet_stage(remesh)
bonnet_stage(conformal-map)
bonnet_stage(align)
bonnet_stage(rasterize-to-icosphere)
bonnet_stage(stack)
bonnet_stage(dirac-reconstruct)
bonnet_stage(cvt)
bonnet_stage(evaluate)
