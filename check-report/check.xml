<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="chassis-sim check" tests="10" failures="0" errors="0" time="8.676">
  <testsuite name="scenarios" tests="10" failures="0" errors="0" skipped="0" time="8.676">
    <testcase classname="scenarios/validation/climb_fall_line_30deg.toml" name="validation climb the 30 deg fall line at 1 m/s" time="0.705" />
    <testcase classname="scenarios/validation/climb_stall_30deg.toml" name="validation climb stalls with a 5 MPa relief" time="0.700" />
    <testcase classname="scenarios/validation/descend_fall_line_30deg.toml" name="validation descend the 30 deg fall line at 2.5 m/s" time="0.656" />
    <testcase classname="scenarios/validation/park_30deg.toml" name="validation park on 30 deg, rigid waist" time="0.674" />
    <testcase classname="scenarios/validation/park_facing_down_30deg.toml" name="validation park facing down the 30 deg fall line" time="1.266" />
    <testcase classname="scenarios/validation/park_facing_up_30deg.toml" name="validation park facing up the 30 deg fall line" time="0.651" />
    <testcase classname="scenarios/validation/park_slides_friction_05.toml" name="validation parked on 30 deg slides at friction 0.5" time="0.665" />
    <testcase classname="scenarios/validation/steady_circle.toml" name="validation steady circle, 25 deg left, rigid waist" time="7.356" />
    <testcase classname="scenarios/validation/tilt_table_articulated.toml" name="validation tilt table, articulated 20 deg left, rigid waist" time="1.751" />
    <testcase classname="scenarios/validation/tilt_table_straight.toml" name="validation tilt table, straight, rigid waist" time="1.611" />
  </testsuite>
</testsuites>
