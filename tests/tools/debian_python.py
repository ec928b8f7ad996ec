"""matplotlib for the tool tests, from the Debian python3 if need be.

The Debian python3 has python3-matplotlib (scripts/setup.sh); another python3 first on the PATH
may not. matplotlib_or_reexec(script) returns the matplotlib module; where it is missing and
/usr/bin/python3 is another interpreter, it runs `script` again with that one (it does not
return); else it returns None.
"""
import os
import sys


def matplotlib_or_reexec(script):
    try:
        import matplotlib
        return matplotlib
    except ImportError:
        if (os.path.exists("/usr/bin/python3")
                and os.path.realpath(sys.executable) != "/usr/bin/python3"):
            os.execv("/usr/bin/python3", ["/usr/bin/python3", script, *sys.argv[1:]])
        return None
