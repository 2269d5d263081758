"""rgdsl.app: the composition layer that Python users, benchmarks and ``rgc`` all call.

Each stage of the pipeline (``lang`` → ``derive`` → ``robot`` → ``mjcf`` → ``exec`` →
``search``/``store``) does one job; the decisions that wire them together for a task live here
once, so a script and the command line cannot disagree: which file a grammar argument names
(:mod:`~rgdsl.app.grammars`), which design a command line describes
(:mod:`~rgdsl.app.designs`), how text settings become typed configs
(:mod:`~rgdsl.app.assignments`), what a search evaluates and when stored results may be reused
(:mod:`~rgdsl.app.evaluator`), which designs a screening search evaluates in full
(:mod:`~rgdsl.app.screening`), how a search job is assembled and resumed
(:mod:`~rgdsl.app.search_job`, several terrains: :mod:`~rgdsl.app.multi_terrain`), which
counting method answers (:mod:`~rgdsl.app.counting`), how a store's designs rank
(:mod:`~rgdsl.app.ranking`), what a result's replay shows (:mod:`~rgdsl.app.replays`) and
how the original's logs become a store (:mod:`~rgdsl.app.log_import`).
The one robot loader sits lower, in :mod:`rgdsl.robot.load`, because the evaluator and the
environments need it too.

Nothing in the stages imports this package; ``cli`` sits on top of it and keeps only options,
display, messages and exit codes. The modules import the heavy stages (MuJoCo, torch) inside
the functions that need them, so importing ``rgdsl.app`` stays cheap.
"""
