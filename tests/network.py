"""This machine's non-loopback address, for the tests that a server
listens on loopback only."""

import socket


def NonLoopbackAddress():
    """This machine's address on a network interface, or None."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        try:
            # No packet is sent: connect() on UDP only picks the route.
            s.connect(("192.0.2.123", 9))
            address = s.getsockname()[0]
        except OSError:
            return None
    return None if address.startswith("127.") else address
