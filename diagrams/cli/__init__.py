"""The ``incapability`` command line, a package of commands.

``registry.COMMANDS`` lists the commands, each a module of this package
with ``Add(subparsers)`` (its arguments) and ``Run(args) -> int`` (what it
does, through the library's keyword-only functions); ``options`` holds
what several commands share, ``exits`` the exit codes and the signal
policy, ``main`` the parser and ``main()``; ``launch`` is the installed
entry point.
"""
