"""The paper's researcher in Python: make Gregor sit, then print what everyone does.

    python3 researcher.py [nats://127.0.0.1:4222] [STAGE] [DIRECTIVE] [SECONDS]
"""

import sys

sys.path.insert(0, __file__.rsplit("/", 2)[0])  # improv_client.py, one folder up

from improv_client import Client, ImprovError  # noqa: E402


def main(argv):
    url = argv[1] if len(argv) > 1 else "nats://127.0.0.1:4222"
    stage = argv[2] if len(argv) > 2 else "improv"
    directive = argv[3] if len(argv) > 3 else 'Gregor "Sit"'
    seconds = float(argv[4]) if len(argv) > 4 else 10
    try:
        with Client(url, stage) as client:
            try:
                client.send(directive)
            except ImprovError as refused:
                print(f"researcher: {refused}", file=sys.stderr)
            for event in client.events(seconds):
                print(event)
    except ImprovError as error:
        print(f"researcher: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
