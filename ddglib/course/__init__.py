"""Course tooling over nbgrader: releasing exercises, grading a class, and proving both work.

The instructor's command is ``ddg-course`` (:mod:`ddglib.course.cli`). Modules: :mod:`.layout`
(where the course's files are), :mod:`.notebooks` (graded cells, secret text, wrong submissions),
:mod:`.nbgrader_glue` (the only module that calls nbgrader), :mod:`.preprocessors` (fixes for
nbgrader pitfalls, named in nbgrader_config.py), :mod:`.release`, :mod:`.submissions`,
:mod:`.grade` (grading a class, one isolated course per student) and :mod:`.check` (the proofs).

Nothing here is imported by ``import ddglib``.
"""
