# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
