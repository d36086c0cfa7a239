# Read by ctest after it has discovered the doctest cases: every case is labelled "unit" and
# either "quick" or "slow", so that `ctest -L quick` is the loop to run while changing code (a
# few minutes on 2 cores) and the whole suite stays the README's test command. Slow: the cases
# that draw every preset or many random styles on the GPU and the CPU, run the path tracers,
# or time the model over many directions; the end-to-end scripts are labelled where they are
# added (tests/CMakeLists.txt).
set(aoas_slow_case_names
  "the cloud panorama"
  "lut tier: within 0.5 %"
  "cloud layer: foreshortened"
  "exports are the same bytes every time"
  "multiple scattering: lut and integrated within"
  "the sun is the brightest texel"
  "path tracer:"
  "property:"
  "the cloud layer draws on the GPU"
  "cloud reference:"
  "GPU (headless EGL) and CPU backends agree"
  "lut drawn from its view table"
  "the reference is converged"
  "integrated converges to the reference"
  "accuracy: every tier against the reference"
  "the preview draws the sun"
  "every ground mode, compiled in"
)
foreach(aoas_list IN ITEMS aoas_core_tests_TESTS aoas_export_tests_TESTS aoas_editor_tests_TESTS)
  foreach(aoas_case IN LISTS ${aoas_list})
    set(aoas_speed quick)
    foreach(aoas_slow IN LISTS aoas_slow_case_names)
      string(FIND "${aoas_case}" "${aoas_slow}" aoas_at)
      if(aoas_at EQUAL 0)
        set(aoas_speed slow)
      endif()
    endforeach()
    set_tests_properties("${aoas_case}" PROPERTIES LABELS "unit;${aoas_speed}")
  endforeach()
endforeach()
