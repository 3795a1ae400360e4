"""The course: everything for teaching and grading with the kit, apart from the math.

Nothing here is imported by ``import ddglib``, and the math modules never import it (see
docs/architecture.md). By role:

* what the exercise notebooks import (the student's kernel; numpy, scipy and ddglib only):
  :mod:`.grading` (``from ddglib.course import grading as G``: the test-cell checks),
  :mod:`.diagnoses` (what a wrong result most likely is) and :mod:`.figures` (pictures of it);
* the instructor's command ``ddg-course`` (:mod:`.cli`): :mod:`.release`, :mod:`.grade`
  (a class, one isolated course per student), :mod:`.handback` (feedback again after grading by
  hand), :mod:`.export`, and :mod:`.check` (the proofs the test command runs);
* a term's bookkeeping: :mod:`.submissions` (every entry of a submissions folder accounted
  for), :mod:`.roster`, :mod:`.deadlines`, :mod:`.manual` (manual grades kept over regrades),
  :mod:`.planning`, :mod:`.state`, :mod:`.tables`, :mod:`.gradebook`;
* trusted grading: :mod:`.sandbox` and :mod:`.cgroups` (where student code runs), :mod:`.kernel`
  (nbgrader's kernel in the sandbox), :mod:`.regrade` and :mod:`._regrade_worker` (every test
  cell checked again outside the student's process), :mod:`.integrity` (the two put together),
  :mod:`.feedback`, :mod:`.notices` and :mod:`.sanitize` (pages built from trusted data, made
  safe to open);
* nbgrader itself: :mod:`.nbgrader_glue` runs its converters and reads its gradebook,
  :mod:`.preprocessors` fixes two of its pitfalls; :mod:`.layout` and :mod:`.notebooks` read the
  course's folders and notebooks.
"""
