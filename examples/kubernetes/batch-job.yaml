# A Kubernetes Indexed Job labelling a dataset with `boxgrasp batch`: 20 pods, each one shard of
# the manifest (Kubernetes sets $JOB_COMPLETION_INDEX in each pod; boxgrasp reads it, and
# --shard-count must equal `completions`), all writing into one shared volume. Applying the Job
# again after it ends resumes: complete objects are skipped, failed ones tried again.
#
#   kubectl apply -f examples/kubernetes/batch-job.yaml
#   kubectl logs -l job-name=boxgrasp-batch       # one JSON line per finished object
#   # then, in any pod mounting the volume: boxgrasp merge /data/dataset
apiVersion: batch/v1
kind: Job
metadata:
  name: boxgrasp-batch
spec:
  completionMode: Indexed
  completions: 20
  parallelism: 20
  # A crashed or evicted pod is retried twice; exit code 4 (some objects failed, each recorded
  # in its error.json, the others written) would fail again the same way: not retried.
  backoffLimitPerIndex: 2
  podFailurePolicy:
    rules:
      - action: FailIndex
        onExitCodes:
          containerName: batch
          operator: In
          values: [4]
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: batch
          # Any image holding the `boxgrasp` binary (cargo install --path crates/boxgrasp-cli).
          image: boxgrasp:latest
          command:
            - boxgrasp
            - batch
            - /data/manifest.txt
            - --out
            - /data/dataset
            - --shard-count
            - "20"
            - --hand
            - softhand-paper
            - --boxes
            - "5"
            - --per-box
            - "40"
            - --seed
            - "0"
            - --success-criterion
            - all
            - --threads
            - "2"
            - --progress
            - json
          resources:
            requests:
              cpu: "2"
              memory: 2Gi
            limits:
              cpu: "2"
              memory: 2Gi
          volumeMounts:
            - name: data
              mountPath: /data
      volumes:
        - name: data
          persistentVolumeClaim:
            # ReadWriteMany: every pod writes its objects into the same folder.
            claimName: boxgrasp-data
