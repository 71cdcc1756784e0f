"""reseal.py FILE - recompute the seal of a sealed mpsfem file (model or checkpoint) in place, as
h5_commit_sealed writes it (common/h5.c): the tests edit a file through HDF5 (h5py) and reseal
it to reach the checks that lie below the seal (Fletcher32, the record hash, counts)."""
import sys
M = (1 << 64) - 1
def mix(h, b):  # h5_hash_mix
    n = len(b)
    for i in range(8):
        h = ((h ^ ((n >> (8 * i)) & 0xff)) * 0x100000001b3) & M
    k = 0
    while n - k >= 8:
        h = ((h ^ int.from_bytes(b[k:k + 8], 'little')) * 0x100000001b3) & M
        h ^= h >> 29
        k += 8
    for c in b[k:]:
        h = ((h ^ c) * 0x100000001b3) & M
    return h
f = sys.argv[1]
body = open(f, 'rb').read()[512:]
seal = ('mpsfem-seal 1\nbytes %d\nhash %016x\n' % (len(body), mix(0xcbf29ce484222325, body))).encode()
open(f, 'wb').write(seal + bytes(512 - len(seal)) + body)
