# svr-client and svr-loadtest (a later issue)
