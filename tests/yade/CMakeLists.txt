# Cross-checks against YADE 2023.02a (Debian's yade; the scripts are in yade_scripts/ at the top
# level): plain /usr/bin/python3 scripts taking the shearperm binary, each under 5 minutes on the
# 2-core machine; they exit 77 (reported as skipped) where `yade` is not on PATH.
shearperm_script_test(crosscheck.yade_impact yade/test_impact.py crosscheck 300)
shearperm_script_test(crosscheck.yade_compaction yade/test_compaction.py crosscheck 600)
shearperm_script_test(crosscheck.yade_shear yade/test_shear.py crosscheck 900)
set_tests_properties(crosscheck.yade_impact crosscheck.yade_compaction crosscheck.yade_shear PROPERTIES SKIP_RETURN_CODE 77)
