"""The ``bubblerep`` command: thin — parse, call the library, write.

One module per stage, named as its rules file in ``workflow/rules/`` (``physics``, ``figures``, ``training``,
``sweep``, ``sweep_statistics``, ``learning``, ``evaluate``, ``maps``, ``robustness``, ``report``,
``publish``), and the commands no rule runs (``bookkeeping``, ``digests``, ``schema``, ``simulate``),
each declaring its own subcommands; ``common`` holds what they share (parsing, writing); ``app``
gathers them into the parser and runs it.
``reference`` stands beside the app (``bubblerep-reference``: the generated reference pages).
Run ``bubblerep --help`` or ``bubblerep STAGE --help``.
"""


def main(argv=None) -> int:
    """Run the command line (``argv``: the arguments after ``bubblerep``; default ``sys.argv[1:]``)."""
    # imported here, not at module level: the pipeline hashes this package's __init__ into every
    # rule, and the gathered parser would tie every stage's command module to every rule
    from .app import main as run

    return run(argv)
