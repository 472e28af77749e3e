# zeroset batch as a Kubernetes Indexed Job: pod I of N renders shard I/N of the scenes (the
# index comes from JOB_COMPLETION_INDEX, which Kubernetes sets in every pod of an Indexed Job)
# into /data/out/shard-I on a shared volume. When the Job is complete, merge the shards:
#
#   kubectl apply -f examples/batch/k8s-indexed-job.yaml
#   kubectl wait --for=condition=complete job/zeroset-batch --timeout=30m
#   zeroset batch merge /data/out/shard-* -o /data/out/merged    # e.g. in a pod on the volume
#
# The image is any image with zeroset on its PATH (built from this repository); the volume
# claim zeroset-batch holds scenes/, references/ and receives out/. SHARDS must equal
# completions. A shard with differences (exit code 3) still completes: its results are what the
# merge reports on, and the merge's exit code says whether everything passed. Bad input (2) fails
# the Job at once; errors (4) and crashes are retried up to backoffLimit.
apiVersion: batch/v1
kind: Job
metadata:
  name: zeroset-batch
  labels:
    app.kubernetes.io/name: zeroset-batch
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  backoffLimit: 2
  podFailurePolicy:
    rules:
      - action: FailJob
        onExitCodes:
          containerName: zeroset
          operator: In
          values: [2]
  template:
    metadata:
      labels:
        app.kubernetes.io/name: zeroset-batch
    spec:
      restartPolicy: Never
      containers:
        - name: zeroset
          image: zeroset:latest
          imagePullPolicy: IfNotPresent
          workingDir: /data
          env:
            - name: SHARDS
              value: "4"
            - name: THREADS
              value: "2"
            - name: SCENES
              value: /data/scenes
            - name: REFERENCES
              value: /data/references
            - name: OUT
              value: /data/out
          command: ["/bin/sh", "-c"]
          args:
            - |
              zeroset batch "$SCENES" --references "$REFERENCES" -o "$OUT/shard-$JOB_COMPLETION_INDEX" \
                --shard "$JOB_COMPLETION_INDEX/$SHARDS" --threads "$THREADS"
              code=$?
              if [ "$code" -eq 3 ]; then exit 0; fi
              exit "$code"
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            claimName: zeroset-batch
