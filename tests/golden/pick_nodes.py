# Prints "ROOT TIP" node indices for tests/golden/outputs.sh: the first joint of the first skin (node
# 0 without skins) and the joint of that skin deepest below it (itself when it has no joint child).
import json, struct, sys

def load(path):
    data = open(path, 'rb').read()
    if data[:4] == b'glTF':
        length = struct.unpack_from('<I', data, 12)[0]
        return json.loads(data[20:20 + length])
    return json.loads(data)

doc = load(sys.argv[1])
nodes = doc.get('nodes', [])
skins = doc.get('skins', [])
if not skins:
    print(0, 1 if len(nodes) > 1 else 0)
    sys.exit()
joints = skins[0]['joints']
joint_set = set(joints)
root = joints[0]
best, best_depth = root, 0
stack = [(root, 0)]
while stack:
    n, d = stack.pop()
    if d > best_depth:
        best, best_depth = n, d
    for c in nodes[n].get('children', []):
        if c in joint_set:
            stack.append((c, d + 1))
print(root, best)
