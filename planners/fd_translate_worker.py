"""A long-lived Fast Downward translator process (run as a script, not imported).

Python start-up and the translator's imports cost more than translating the small tasks the TAMP
solver sends, so planners.downward keeps one of these running. Protocol, one line each way: the
parent writes "DOMAIN<TAB>PROBLEM<TAB>SAS" (paths), the worker answers "ok" or "error <message>".
The translator's own output goes to /dev/null. argv[1] is the folder holding the fast_downward package.
"""

import os
import sys


def main() -> None:
    sys.path.insert(0, sys.argv[1])
    from fast_downward.translate import main as translate_main
    from fast_downward.translate import options

    reply = os.fdopen(os.dup(sys.stdout.fileno()), "w", buffering=1)
    devnull = open(os.devnull, "w")
    sys.stdout = devnull
    os.dup2(devnull.fileno(), 1)
    for line in sys.stdin:
        domain, problem, sas = line.rstrip("\n").split("\t")
        try:
            options.set_options([domain, problem, "--sas-file", sas])
            translate_main.main()
            reply.write("ok\n")
        except BaseException as err:  # the translator reports some input errors with sys.exit
            reply.write(f"error {type(err).__name__}: {str(err).splitlines()[0] if str(err) else ''}\n")


if __name__ == "__main__":
    main()
