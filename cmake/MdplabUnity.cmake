# Unity builds (CMAKE_UNITY_BUILD, on by default in the top CMakeLists.txt) compile a target's
# sources in batches, so two files of one target must not define the same name in their
# anonymous namespaces. The files below do (their helper or constant shares a name with
# another file's), so they are compiled on their own. They are listed by file name (or the end
# of their path), not by folder, so that the list stays right when a file moves between the
# layers (apps/mdplab <-> apps/lab).
#
# A new clash shows as "redefinition of ..." or "call of overloaded ... is ambiguous" in a
# Unity/unity_N_cxx.cxx file: rename the helper, or add the file here. -DCMAKE_UNITY_BUILD=OFF
# builds file by file.
set(MDPLAB_UNITY_SKIP
    # lib/mdp/solve: sci(), kUnit
    modified_policy_iteration.cpp policy_evaluation.cpp policy_iteration.cpp policy_system.cpp
    ssp.cpp value_iteration.cpp
    # problems/: trim()
    problems/registry.cpp
    # the CLI and the lab: number_or_null(), csv_field(), csv_number(), pendulum_result_json(),
    # display_width(); the classic experiments' kEpisodes, kBookRuns, kAlpha ...
    cmd_pendulum.cpp compare_report.cpp learn_report.cpp lab/render.cpp classic/cartpole.cpp
    classic/cliff.cpp classic/dyna_maze.cpp classic/max_bias.cpp classic/n_step.cpp
    classic/td_lambda.cpp classic/td_vs_mc.cpp
    # the tour: thousands(), pct(); a walkthrough's kDefaultEpisodes (learner_setup.hpp's too)
    tour_pendulum.cpp walkthrough_prediction.cpp
    # tests/cli: slurp(), without_timing(), split_words()
    test_experiment_cli.cpp test_reliability_cli.cpp test_walkthrough_docs_cli.cpp)

# Marks the sources of `target` listed above SKIP_UNITY_BUILD_INCLUSION.
function(mdplab_unity_skips target)
  get_target_property(sources ${target} SOURCES)
  foreach(src IN LISTS sources)
    get_filename_component(name ${src} NAME)
    set(skip OFF)
    foreach(entry IN LISTS MDPLAB_UNITY_SKIP)
      if(entry STREQUAL name OR src MATCHES "/${entry}$")
        set(skip ON)
      endif()
    endforeach()
    if(skip)
      set_source_files_properties(${src} TARGET_DIRECTORY ${target}
                                  PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
    endif()
  endforeach()
endfunction()
