# A sweep as a Kubernetes Indexed Job: one pod per shard (completionIndex 0..N-1 → shard
# K = index + 1 of N), each writing its own folder on a shared volume; then merge, e.g. with
#   kubectl run merge --image=... -- chassis-sim merge /results/shard-* --out /results/merged
# (or a second Job that mounts the same claim).
#
# Failed pods are retried (backoffLimitPerIndex); a retried shard skips the cases its earlier
# attempt finished, because every finished case is written atomically to the shared volume.
apiVersion: batch/v1
kind: Job
metadata:
  name: chassis-paper-sweep
spec:
  completionMode: Indexed
  completions: 8          # N: the number of shards
  parallelism: 8
  backoffLimitPerIndex: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: sweep
          # An image with the chassis-sim binary and the repository's scenarios/ and assets/.
          image: registry.example.invalid/forest-chassis-sim:0.1.0
          workingDir: /opt/chassis-sim
          command: ["/bin/sh", "-c"]
          args:
            - >
              K=$((JOB_COMPLETION_INDEX + 1));
              exec chassis-sim sweep scenarios/sweeps/paper_speed_articulation.sweep.toml
              --out /results/shard-$K --shard $K/8 --jobs 2
          resources:
            requests: { cpu: "2", memory: "1Gi" }
            limits: { cpu: "2", memory: "1Gi" }
          volumeMounts:
            - { name: results, mountPath: /results }
      volumes:
        - name: results
          persistentVolumeClaim:
            claimName: chassis-sweep-results   # ReadWriteMany: every pod writes its own folder
