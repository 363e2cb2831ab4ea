# svr-server (a later issue)
