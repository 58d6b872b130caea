<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="graspcheck" tests="100" failures="1" errors="0" time="59.700">
  <testsuite name="default" tests="100" failures="1" errors="0" time="59.700">
    <testcase classname="graspcheck.default.u_bracket" name="parallel_jaw.close" time="0.414">
      <system-out>12 trials: dropped 5, held 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="parallel_jaw.gravity6" time="0.414">
      <system-out>12 trials: held 7, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="parallel_jaw.shake" time="0.414">
      <system-out>12 trials: held 7, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="parallel_jaw.wrench" time="0.414">
      <system-out>12 trials: held 7, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="parallel_jaw.lift" time="0.414">
      <system-out>12 trials: held 7, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="three_contact.close" time="0.529">
      <system-out>12 trials: dropped 5, held 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="three_contact.gravity6" time="0.529">
      <system-out>12 trials: dropped 1, held 6, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="three_contact.shake" time="0.529">
      <system-out>12 trials: dropped 1, held 5, not-run 5, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="three_contact.wrench" time="0.529">
      <system-out>12 trials: held 7, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.u_bracket" name="three_contact.lift" time="0.529">
      <system-out>12 trials: dropped 1, held 6, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="parallel_jaw.close" time="0.301">
      <system-out>12 trials: dropped 6, held 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="parallel_jaw.gravity6" time="0.301">
      <system-out>12 trials: dropped 1, not-run 6, slipped 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="parallel_jaw.shake" time="0.301">
      <system-out>12 trials: held 4, not-run 6, slipped 2</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="parallel_jaw.wrench" time="0.301">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="parallel_jaw.lift" time="0.301">
      <system-out>12 trials: held 5, not-run 6, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="three_contact.close" time="0.424">
      <system-out>12 trials: dropped 7, held 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="three_contact.gravity6" time="0.424">
      <system-out>12 trials: not-run 7, slipped 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="three_contact.shake" time="0.424">
      <system-out>12 trials: held 1, not-run 7, slipped 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="three_contact.wrench" time="0.424">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.bottle" name="three_contact.lift" time="0.424">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="parallel_jaw.close" time="0.092">
      <system-out>12 trials: dropped 11, held 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="parallel_jaw.gravity6" time="0.092">
      <system-out>12 trials: held 1, not-run 11</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="parallel_jaw.shake" time="0.092">
      <system-out>12 trials: held 1, not-run 11</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="parallel_jaw.wrench" time="0.092">
      <system-out>12 trials: held 1, not-run 11</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="parallel_jaw.lift" time="0.092">
      <system-out>12 trials: held 1, not-run 11</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="three_contact.close" time="0.242">
      <system-out>12 trials: dropped 9, held 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="three_contact.gravity6" time="0.242">
      <system-out>12 trials: held 3, not-run 9</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="three_contact.shake" time="0.242">
      <system-out>12 trials: dropped 1, held 2, not-run 9</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="three_contact.wrench" time="0.242">
      <system-out>12 trials: held 3, not-run 9</system-out>
    </testcase>
    <testcase classname="graspcheck.default.mug" name="three_contact.lift" time="0.242">
      <system-out>12 trials: held 3, not-run 9</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="parallel_jaw.close" time="2.169">
      <system-out>12 trials: dropped 2, held 9, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="parallel_jaw.gravity6" time="2.169">
      <system-out>12 trials: held 7, not-run 3, slipped 2</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="parallel_jaw.shake" time="2.169">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="parallel_jaw.wrench" time="2.169">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="parallel_jaw.lift" time="2.169">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="three_contact.close" time="0.872">
      <system-out>12 trials: dropped 4, held 7, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="three_contact.gravity6" time="0.872">
      <system-out>12 trials: dropped 1, held 3, not-run 5, slipped 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="three_contact.shake" time="0.872">
      <system-out>12 trials: held 6, not-run 5, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="three_contact.wrench" time="0.872">
      <system-out>12 trials: held 7, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.glass" name="three_contact.lift" time="0.872">
      <system-out>12 trials: dropped 1, held 6, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="parallel_jaw.close" time="0.612">
      <system-out>12 trials: dropped 4, held 8</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="parallel_jaw.gravity6" time="0.612">
      <system-out>12 trials: held 8, not-run 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="parallel_jaw.shake" time="0.612">
      <system-out>12 trials: held 8, not-run 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="parallel_jaw.wrench" time="0.612">
      <system-out>12 trials: held 8, not-run 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="parallel_jaw.lift" time="0.612">
      <system-out>12 trials: held 8, not-run 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="three_contact.close" time="0.687">
      <system-out>12 trials: dropped 3, held 9</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="three_contact.gravity6" time="0.687">
      <system-out>12 trials: held 8, not-run 3, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="three_contact.shake" time="0.687">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="three_contact.wrench" time="0.687">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.box" name="three_contact.lift" time="0.687">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="parallel_jaw.close" time="0.549">
      <system-out>12 trials: dropped 5, held 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="parallel_jaw.gravity6" time="0.549">
      <system-out>12 trials: dropped 1, held 6, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="parallel_jaw.shake" time="0.549">
      <system-out>12 trials: held 6, not-run 5, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="parallel_jaw.wrench" time="0.549">
      <system-out>12 trials: held 7, not-run 5</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="parallel_jaw.lift" time="0.549">
      <system-out>12 trials: held 6, not-run 5, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="three_contact.close" time="0.531">
      <system-out>12 trials: dropped 6, held 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="three_contact.gravity6" time="0.531">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="three_contact.shake" time="0.531">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="three_contact.wrench" time="0.531">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.cylinder" name="three_contact.lift" time="0.531">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="parallel_jaw.close" time="0.682">
      <system-out>12 trials: dropped 2, held 9, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="parallel_jaw.gravity6" time="0.682">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="parallel_jaw.shake" time="0.682">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="parallel_jaw.wrench" time="0.682">
      <system-out>12 trials: held 9, not-run 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="parallel_jaw.lift" time="0.682">
      <system-out>12 trials: held 8, not-run 3, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="three_contact.close" time="0.447">
      <system-out>12 trials: dropped 5, held 5, slipped 2</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="three_contact.gravity6" time="0.447">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="three_contact.shake" time="0.447">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="three_contact.wrench" time="0.447">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.sphere" name="three_contact.lift" time="0.447">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="parallel_jaw.close" time="0.570">
      <system-out>12 trials: dropped 7, held 4, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="parallel_jaw.gravity6" time="0.570">
      <system-out>12 trials: held 4, not-run 8</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="parallel_jaw.shake" time="0.570">
      <system-out>12 trials: held 4, not-run 8</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="parallel_jaw.wrench" time="0.570">
      <system-out>12 trials: held 4, not-run 8</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="parallel_jaw.lift" time="0.570">
      <system-out>12 trials: held 4, not-run 8</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="three_contact.close" time="0.353">
      <system-out>12 trials: dropped 9, held 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="three_contact.gravity6" time="0.353">
      <system-out>12 trials: held 2, not-run 9, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="three_contact.shake" time="0.353">
      <system-out>12 trials: held 2, not-run 9, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="three_contact.wrench" time="0.353">
      <system-out>12 trials: held 3, not-run 9</system-out>
    </testcase>
    <testcase classname="graspcheck.default.torus" name="three_contact.lift" time="0.353">
      <system-out>12 trials: held 3, not-run 9</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="parallel_jaw.close" time="0.588">
      <system-out>12 trials: dropped 2, held 10</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="parallel_jaw.gravity6" time="0.588">
      <system-out>12 trials: held 9, not-run 2, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="parallel_jaw.shake" time="0.588">
      <system-out>12 trials: held 9, not-run 2, slipped 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="parallel_jaw.wrench" time="0.588">
      <system-out>12 trials: held 10, not-run 2</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="parallel_jaw.lift" time="0.588">
      <system-out>12 trials: held 10, not-run 2</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="three_contact.close" time="0.748">
      <system-out>12 trials: dropped 4, held 8</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="three_contact.gravity6" time="0.748">
      <system-out>12 trials: held 8, not-run 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="three_contact.shake" time="0.748">
      <system-out>12 trials: held 8, not-run 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="three_contact.wrench" time="0.748">
      <system-out>12 trials: held 8, not-run 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.t_handle" name="three_contact.lift" time="0.748">
      <system-out>12 trials: held 8, not-run 4</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="parallel_jaw.close" time="0.589">
      <failure type="trial-failed" message="unstable or crashed trials">grasp 17 unstable: penetration while closing</failure>
      <system-out>12 trials: dropped 6, held 5, unstable 1</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="parallel_jaw.gravity6" time="0.589">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="parallel_jaw.shake" time="0.589">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="parallel_jaw.wrench" time="0.589">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="parallel_jaw.lift" time="0.589">
      <system-out>12 trials: held 5, not-run 7</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="three_contact.close" time="0.540">
      <system-out>12 trials: dropped 3, held 6, slipped 3</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="three_contact.gravity6" time="0.540">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="three_contact.shake" time="0.540">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="three_contact.wrench" time="0.540">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
    <testcase classname="graspcheck.default.l_bracket" name="three_contact.lift" time="0.540">
      <system-out>12 trials: held 6, not-run 6</system-out>
    </testcase>
  </testsuite>
</testsuites>
